#!/usr/bin/env python3
"""bench/stiff_scipy.py - the default dosing cycles with SciPy's solve_ivp, next to libdose.

The dosing model (docs/model.md sections 1-5 with the defaults of the parameter table,
src/model/params.c) written again in Python for scipy.integrate.solve_ivp, the way a Python user
would: one right-hand side per drive, the mode's events as event functions (terminal for mode
changes, cam phase boundaries and the cycle end; non-terminal, only located, for the valves, the
unloading kink and cavitation), and a loop that applies the mode change after each terminal
event and restarts solve_ivp there. Tolerances as libdose's: rtol, and atol_i = rtol * scale_i
with the model's state scales.

  python3 bench/stiff_scipy.py [--repeat N] [--build DIR] [--no-c] [--c-tsv FILE] [--quick] [--markdown]

What the SciPy rows measure: solve_ivp driving a right-hand side written in Python/NumPy (one
Python call per evaluation, about 10-20 us each against libdose's 20-40 ns in C), and the event
functions in Python too. So they measure what a Python user gets from SciPy, not SciPy's
integrator alone.

- radau: Radau with SciPy's finite-difference Jacobian (n Python right-hand sides per Jacobian)
  runs full cycles at several rtols.
- radau-j: the same with the drives' analytic Jacobian written in Python (Hydraulic.jac, Cam.jac:
  the exact derivatives, checked against central differences when the script starts).
- RK45 would take 15-20 s per cycle (about 250,000 steps: its step is held near 1e-5 s by
  stability), so it is timed over 8 windows of 1% of the cycle, spread evenly across it, each
  started from the state of a Radau rtol-1e-8 run at that instant, and scaled by cycle duration /
  total window length (marked rk45* in the table; its error is not available).
- Unless --no-c, it runs DIR/bench/stiff --tsv (DIR: --build, default build/ of the project, as
  the Makefile's BUILD; libdose DOPRI5, RODAS4, Rodas5P and SUNDIALS CVODE in four settings:
  defaults, tuned, with the analytic Jacobian, and the best of a grid of settings per drive and
  rtol; `make bench` builds it) or
  reads that program's output from --c-tsv, checks that the SciPy cycles agree with the libdose
  reference (DOPRI5, rtol 1e-10), and prints one table with every solver and the ratios of
  each libdose stiff method (RODAS4, Rodas5P) to each, at the same rtol and at matched accuracy.

Timings are the best of --repeat trials (default 3), interleaved over the configurations; a run
longer than 2 s is not repeated. They are the process's CPU time (time.process_time, as the C
benchmarks' CLOCK_PROCESS_CPUTIME_ID): on a shared machine the time other processes run does not
count.
"""

import argparse
import copy
import math
import os
import subprocess
import sys
import time
import warnings

import numpy as np
import scipy
from scipy.integrate import solve_ivp

PI = math.pi
TWO_PI = 2.0 * math.pi

# ---- parameters (docs/model.md section 9, the table of src/model/params.c) and derived constants (section 2) ---------------------------


def default_params(drive):
    hyd = drive == "hydraulic"
    return dict(
        w0=157.08, Mk=5.7, sk=0.36, I_motor=8e-4,
        gear_ratio=1.0 if hyd else 15.0, gear_eff=1.0 if hyd else 0.9,
        I_shaft=2e-4 if hyd else 0.02, b_shaft=1e-4,
        L=0.020, mass=1.5 if hyd else 0.8,
        c_spring=5000.0 if hyd else 2000.0, x0=0.020 if hyd else 0.010,
        F0=20.0,
        disp=dict(bore=0.020, rod=0.012, dead=2e-6, wall=0.005, E_wall=2.0e11, E_liq=2.2e9,
                  f=0.05, H=0.008, h=50.0),
        power=dict(bore=0.040, rod=0.012, dead=2e-5, wall=0.006, E_wall=2.0e11, E_liq=1.5e9,
                   f=0.05, H=0.008, h=50.0),
        gear_b=0.010, gear_m=0.0015, gear_z=10.0, pump_eta=0.9,
        p0=1e5, G_unload=2e-7,
        p_supply=1.5e5, p_press=6.0e6, p7=1e5, p8=1e5,
        G_supply=2e-7, G_press=6e-8, delta=0.0, p_vap=2.3e3,
        cam_phases=(PI, 0.0, PI, 0.0),  # rise, dwell top, return, dwell bottom
        cam_friction=0.05, t_max=10.0,
    )


def compressibility(c):
    return (1.0 + c["bore"] * c["E_liq"] / (c["wall"] * c["E_wall"])) / c["E_liq"]


def kloss(p, omega_m):
    s = (p["w0"] - omega_m) / p["w0"]
    return 2.0 * p["Mk"] * s * p["sk"] / (s * s + p["sk"] ** 2)


def valve(G, dp, delta):
    if not dp > 0.0:
        return 0.0
    if delta > 0.0:
        return G * dp / math.sqrt(math.sqrt(dp * dp + delta * delta))
    return G * math.sqrt(dp)


def orifice(G, dp):
    return G * math.sqrt(dp) if dp >= 0.0 else -G * math.sqrt(-dp)


# ---- derivatives for the analytic Jacobians (radau-j) --------------------------------------------
# What a Python user would write: the exact derivatives of the right-hand side, with the valves'
# and the orifice's infinite slope at dp = 0 cut at an ulp of the line pressure (as libdose's
# exact tangent, src/model/jacobian_elements.c, without its treatment of the kink).


def kloss_slope(p, omega_m):
    """d kloss / d omega_m"""
    s = (p["w0"] - omega_m) / p["w0"]
    den = s * s + p["sk"] ** 2
    return -2.0 * p["Mk"] * p["sk"] * (p["sk"] ** 2 - s * s) / (den * den) / p["w0"]


def valve_slope(G, dp, delta, line):
    """d valve / d dp"""
    if not dp > 0.0:
        return 0.0
    dp = max(dp, 2.2e-16 * max(abs(line), 1.0))
    if delta > 0.0:
        r = dp * dp + delta * delta
        return G * (0.5 * dp * dp + delta * delta) / (r * math.sqrt(math.sqrt(r)))
    return 0.5 * G / math.sqrt(dp)


def orifice_slope(G, dp, line):
    return 0.5 * G / math.sqrt(max(abs(dp), 2.2e-16 * max(abs(line), 1.0)))


def sign(x):
    return float(x > 0.0) - float(x < 0.0)


# Plunger modes (libdose's DOSE_MODE_*)
STUCK, SLIDE_FWD, SLIDE_BWD, AT_BOTTOM, AT_TOP = 0, 1, 2, 3, 4


def event(fn, terminal, direction, name):
    fn.terminal, fn.direction, fn.__name__ = terminal, direction, name
    return fn


class Hydraulic:
    """Motor -> gear pump -> power cylinder -> plunger, spring return; stick/slide/stop modes."""

    name = "hydraulic"
    n = 9

    def __init__(self, p):
        self.p = p
        d, w = p["disp"], p["power"]
        self.A1 = PI * w["bore"] ** 2 / 4
        self.A2 = PI * d["bore"] ** 2 / 4
        self.A3 = PI * (w["bore"] ** 2 - w["rod"] ** 2) / 4
        self.A4 = PI * (d["bore"] ** 2 - d["rod"] ** 2) / 4
        self.B4 = w["h"] + d["h"]
        self.B5 = PI * w["f"] * w["bore"] * w["H"] / 2
        self.B6 = PI * d["f"] * d["bore"] * d["H"] / 2
        self.B7 = PI * w["f"] * (w["bore"] + w["rod"]) * w["H"] / 2
        self.B8 = PI * d["f"] * (d["bore"] + d["rod"]) * d["H"] / 2
        self.K1, self.K2 = compressibility(w), compressibility(d)
        bm2 = p["gear_b"] * p["gear_m"] ** 2
        self.g1, self.g2 = bm2 * (p["gear_z"] + 1.0), bm2 * p["gear_z"] * p["pump_eta"]
        self.inertia = p["I_motor"] * p["gear_ratio"] ** 2 + p["I_shaft"]
        self.v_geometric = self.A2 * p["L"]
        # the constant parts of the forces
        self.F_const = -self.A3 * p["p7"] + self.A4 * p["p8"] - p["c_spring"] * p["x0"]
        self.F0_const = p["F0"] + self.B7 * abs(p["p7"]) + self.B8 * abs(p["p8"])

    def initial(self):
        p = self.p
        self.u, self.mode, self.reached_top, self.done, self.cavitation = 1.0, AT_BOTTOM, False, False, False
        y = np.array([0.0, p["w0"] / p["gear_ratio"], 0.0, 0.0, p["p0"], p["p_supply"], 0.0, 0.0, 0.0])
        return self.begin_segment(y)

    def scales(self):
        p = self.p
        omega = p["w0"] / p["gear_ratio"]
        pressure = max(p["p_press"], p["p_supply"], p["p0"])
        speed = self.g2 * omega / self.A1
        return np.array([1.0, omega, p["L"], speed, pressure, pressure, self.v_geometric, self.v_geometric,
                         self.v_geometric * pressure])

    def force(self, x, p_pow, p_disp):
        return self.A1 * p_pow - self.A2 * p_disp + self.F_const - self.p["c_spring"] * x

    def breakaway(self, p_pow, p_disp):
        return self.F0_const + self.B5 * abs(p_pow) + self.B6 * abs(p_disp)

    def rhs(self, t, y):
        p = self.p
        omega, x, v, p_pow, p_disp = y[1], y[2], y[3], y[4], y[5]
        i = p["gear_ratio"]
        motor = self.u * kloss(p, i * omega)
        domega = (motor * i * p["gear_eff"] - self.g1 * (p_pow - p["p0"]) - p["b_shaft"] * omega) / self.inertia
        if self.mode == SLIDE_FWD or self.mode == SLIDE_BWD:
            direction = 1.0 if self.mode == SLIDE_FWD else -1.0
            friction = self.breakaway(p_pow, p_disp) + self.B4 * abs(v)
            dx, dv = v, (self.force(x, p_pow, p_disp) - friction * direction) / p["mass"]
        else:
            dx = dv = 0.0
        q_out = valve(p["G_press"], p_disp - p["p_press"], p["delta"])
        q_in = valve(p["G_supply"], p["p_supply"] - p_disp, p["delta"])
        q_unload = (1.0 - self.u) * orifice(p["G_unload"], p_pow - p["p0"])
        dp_pow = (self.g2 * omega - q_unload - self.A1 * v) / (self.K1 * (p["power"]["dead"] + self.A1 * x))
        dp_disp = (self.A2 * v - q_out + q_in) / (self.K2 * (p["disp"]["dead"] + self.A2 * (p["L"] - x)))
        return np.array([omega, domega, dx, dv, dp_pow, dp_disp, q_out, q_in, motor * i * omega])

    def jac(self, t, y):
        p = self.p
        omega, x, v, p_pow, p_disp = y[1], y[2], y[3], y[4], y[5]
        i = p["gear_ratio"]
        J = np.zeros((9, 9))
        motor = self.u * kloss(p, i * omega)
        dmotor = self.u * kloss_slope(p, i * omega) * i
        J[0, 1] = 1.0
        J[1, 1] = (dmotor * i * p["gear_eff"] - p["b_shaft"]) / self.inertia
        J[1, 4] = -self.g1 / self.inertia
        if self.mode == SLIDE_FWD or self.mode == SLIDE_BWD:
            direction = 1.0 if self.mode == SLIDE_FWD else -1.0
            m = p["mass"]
            J[2, 3] = 1.0
            J[3, 2] = -p["c_spring"] / m
            J[3, 3] = -self.B4 * sign(v) * direction / m
            J[3, 4] = (self.A1 - self.B5 * sign(p_pow) * direction) / m
            J[3, 5] = (-self.A2 - self.B6 * sign(p_disp) * direction) / m
        d_out = valve_slope(p["G_press"], p_disp - p["p_press"], p["delta"], p["p_press"])
        d_in = valve_slope(p["G_supply"], p["p_supply"] - p_disp, p["delta"], p["p_supply"])
        q_out = valve(p["G_press"], p_disp - p["p_press"], p["delta"])
        q_in = valve(p["G_supply"], p["p_supply"] - p_disp, p["delta"])
        q_unload = (1.0 - self.u) * orifice(p["G_unload"], p_pow - p["p0"])
        d_unload = (1.0 - self.u) * orifice_slope(p["G_unload"], p_pow - p["p0"], p["p0"]) if self.u < 1.0 else 0.0
        c1 = self.K1 * (p["power"]["dead"] + self.A1 * x)
        n1 = self.g2 * omega - q_unload - self.A1 * v
        J[4, 1] = self.g2 / c1
        J[4, 2] = -n1 * self.K1 * self.A1 / (c1 * c1)
        J[4, 3] = -self.A1 / c1
        J[4, 4] = -d_unload / c1
        c2 = self.K2 * (p["disp"]["dead"] + self.A2 * (p["L"] - x))
        n2 = self.A2 * v - q_out + q_in
        J[5, 2] = n2 * self.K2 * self.A2 / (c2 * c2)
        J[5, 3] = self.A2 / c2
        J[5, 5] = (-d_out - d_in) / c2
        J[6, 5] = d_out
        J[7, 5] = -d_in
        J[8, 1] = i * (motor + omega * dmotor)
        return J

    def settle(self, y, rest_mode):
        F, F0 = self.force(y[2], y[4], y[5]), self.breakaway(y[4], y[5])
        if F > F0 and rest_mode != AT_TOP:
            return SLIDE_FWD
        if -F > F0 and rest_mode != AT_BOTTOM:
            return SLIDE_BWD
        return rest_mode

    def begin_segment(self, y):
        if self.mode not in (SLIDE_FWD, SLIDE_BWD):
            y[3] = 0.0
            self.mode = self.settle(y, self.mode)
        return y

    def events(self):
        """(terminal events, located-only events) watched in the current mode."""
        p = self.p
        L = p["L"]
        located = [
            event(lambda t, y: y[5] - p["p_press"], False, 0, "valve_out"),
            event(lambda t, y: p["p_supply"] - y[5], False, 0, "valve_in"),
            event(lambda t, y: y[5] - p["p_vap"], False, -1, "cavitation"),
        ]
        if self.u < 1.0 and p["G_unload"] > 0.0:
            located.append(event(lambda t, y: y[4] - p["p0"], False, 0, "unload"))
        m = self.mode
        if m == SLIDE_FWD:
            terminal = [event(lambda t, y: y[2] - L, True, 1, "top"), event(lambda t, y: y[3], True, -1, "halt")]
        elif m == SLIDE_BWD:
            terminal = [event(lambda t, y: y[2], True, -1, "bottom"), event(lambda t, y: y[3], True, 1, "halt")]
        else:
            terminal = []
            if m in (STUCK, AT_BOTTOM):
                terminal.append(event(lambda t, y: self.force(y[2], y[4], y[5]) - self.breakaway(y[4], y[5]),
                                      True, 1, "break_fwd"))
            if m in (STUCK, AT_TOP):
                terminal.append(event(lambda t, y: -self.force(y[2], y[4], y[5]) - self.breakaway(y[4], y[5]),
                                      True, 1, "break_bwd"))
        return terminal, located

    def on_events(self, names, t, y):
        """Apply the terminal events that fired at t; returns the state to restart from."""
        if "top" in names:
            y[2], y[3], self.mode = self.p["L"], 0.0, AT_TOP
            if not self.reached_top:
                self.reached_top, self.t_forward_end, self.u = True, t, 0.0  # limit switch: motor off
        elif "bottom" in names:
            y[2], y[3], self.mode = 0.0, 0.0, AT_BOTTOM
            self.done = self.reached_top
        elif "halt" in names:
            y[3], self.mode = 0.0, STUCK
        elif "break_fwd" in names:
            self.mode = SLIDE_FWD
        elif "break_bwd" in names:
            self.mode = SLIDE_BWD
        return self.begin_segment(y)


# poly7, the paper's cam law: f, f', f'' of tau
def poly7(tau):
    t2 = tau * tau
    t3 = t2 * tau
    return (t3 * tau * (35.0 - 84.0 * tau + 70.0 * t2 - 20.0 * t3),
            t3 * (140.0 - 420.0 * tau + 420.0 * t2 - 140.0 * t3),
            t2 * (420.0 - 1680.0 * tau + 2100.0 * t2 - 840.0 * t3))


def poly7_jerk(tau):
    """the third derivative of poly7"""
    t2 = tau * tau
    return tau * (840.0 - 5040.0 * tau + 8400.0 * t2 - 4200.0 * t2 * tau)


RISE, DWELL_TOP, RETURN, DWELL_BOTTOM = 0, 1, 2, 3


class Cam:
    """Motor -> gearbox -> cam -> follower; one segment per cam phase (law frozen in the phase)."""

    name = "cam"
    n = 6

    def __init__(self, p):
        self.p = p
        d = p["disp"]
        self.A2 = PI * d["bore"] ** 2 / 4
        self.A4 = PI * (d["bore"] ** 2 - d["rod"] ** 2) / 4
        self.B4 = d["h"]
        self.B6 = PI * d["f"] * d["bore"] * d["H"] / 2
        self.B8 = PI * d["f"] * (d["bore"] + d["rod"]) * d["H"] / 2
        self.K2 = compressibility(d)
        self.inertia = p["I_motor"] * p["gear_ratio"] ** 2 + p["I_shaft"]
        self.v_geometric = self.A2 * p["L"]
        self.inertial = p["mass"] / (1.0 - p["cam_friction"])
        self.lengths = p["cam_phases"]

    def next_phase(self, phase, step):
        for k in range(1, 5):
            c = (phase + step * k) % 4
            if self.lengths[c] > 0.0:
                return c
        return phase

    def initial(self):
        p = self.p
        self.u, self.done, self.cavitation = 1.0, False, False
        self.phase, self.phase_start = RISE, 0.0  # the cycle starts at the start of the rise
        self.phi_cycle_end = TWO_PI
        self.rise_time, self.t_rise_start, self.in_rise = 0.0, 0.0, False
        y = np.array([0.0, p["w0"] / p["gear_ratio"], p["p_supply"], 0.0, 0.0, 0.0])
        return self.begin_segment(y, 0.0)

    def scales(self):
        p = self.p
        pressure = max(p["p_press"], p["p_supply"])
        return np.array([1.0, p["w0"] / p["gear_ratio"], pressure, self.v_geometric, self.v_geometric,
                         self.v_geometric * pressure])

    def profile(self, phi):
        L, beta = self.p["L"], self.lengths[self.phase]
        if self.phase == RISE:
            f, f1, f2 = poly7((phi - self.phase_start) / beta)
            return L * f, L * f1 / beta, L * f2 / (beta * beta)
        if self.phase == RETURN:
            f, f1, f2 = poly7((phi - self.phase_start) / beta)
            return L * (1.0 - f), -L * f1 / beta, -L * f2 / (beta * beta)
        return (L if self.phase == DWELL_TOP else 0.0), 0.0, 0.0

    def rhs(self, t, y):
        p = self.p
        phi, omega, p_disp = y[0], y[1], y[2]
        s, sp, spp = self.profile(phi)
        i = p["gear_ratio"]
        motor = self.u * kloss(p, i * omega)
        v = sp * omega
        friction = (p["F0"] + self.B4 * abs(v) + self.B6 * abs(p_disp) + self.B8 * abs(p["p8"])) * self.motion_sign
        rest = self.A2 * p_disp - self.A4 * p["p8"] + p["c_spring"] * (p["x0"] + s) + friction
        domega = ((motor * i * p["gear_eff"] - sp * self.inertial * spp * omega * omega - sp * rest
                   - p["b_shaft"] * omega) / (self.inertia + self.inertial * sp * sp))
        q_out = valve(p["G_press"], p_disp - p["p_press"], p["delta"])
        q_in = valve(p["G_supply"], p["p_supply"] - p_disp, p["delta"])
        dp = (self.A2 * v - q_out + q_in) / (self.K2 * (p["disp"]["dead"] + self.A2 * (p["L"] - s)))
        return np.array([omega, domega, dp, q_out, q_in, motor * i * omega])

    def jerk(self, phi):
        """d s'' / d phi"""
        L, beta = self.p["L"], self.lengths[self.phase]
        if self.phase in (RISE, RETURN):
            f3 = L * poly7_jerk((phi - self.phase_start) / beta) / beta ** 3
            return f3 if self.phase == RISE else -f3
        return 0.0

    def jac(self, t, y):
        p = self.p
        phi, omega, p_disp = y[0], y[1], y[2]
        s, sp, spp = self.profile(phi)
        sppp = self.jerk(phi)
        i = p["gear_ratio"]
        J = np.zeros((6, 6))
        motor = self.u * kloss(p, i * omega)
        dmotor = self.u * kloss_slope(p, i * omega) * i
        v = sp * omega
        ms = self.motion_sign
        friction = (p["F0"] + self.B4 * abs(v) + self.B6 * abs(p_disp) + self.B8 * abs(p["p8"])) * ms
        rest = self.A2 * p_disp - self.A4 * p["p8"] + p["c_spring"] * (p["x0"] + s) + friction
        rest_phi = p["c_spring"] * sp + self.B4 * sign(v) * ms * spp * omega
        rest_omega = self.B4 * sign(v) * ms * sp
        rest_p = self.A2 + self.B6 * sign(p_disp) * ms
        num = motor * i * p["gear_eff"] - sp * self.inertial * spp * omega * omega - sp * rest - p["b_shaft"] * omega
        den = self.inertia + self.inertial * sp * sp
        num_phi = -self.inertial * (spp * spp + sp * sppp) * omega * omega - (spp * rest + sp * rest_phi)
        num_omega = dmotor * i * p["gear_eff"] - 2.0 * sp * self.inertial * spp * omega - sp * rest_omega - p["b_shaft"]
        den_phi = 2.0 * self.inertial * sp * spp
        J[0, 1] = 1.0
        J[1, 0] = (num_phi * den - num * den_phi) / (den * den)
        J[1, 1] = num_omega / den
        J[1, 2] = -sp * rest_p / den
        d_out = valve_slope(p["G_press"], p_disp - p["p_press"], p["delta"], p["p_press"])
        d_in = valve_slope(p["G_supply"], p["p_supply"] - p_disp, p["delta"], p["p_supply"])
        q_out = valve(p["G_press"], p_disp - p["p_press"], p["delta"])
        q_in = valve(p["G_supply"], p["p_supply"] - p_disp, p["delta"])
        c2 = self.K2 * (p["disp"]["dead"] + self.A2 * (p["L"] - s))
        n2 = self.A2 * v - q_out + q_in
        J[2, 0] = self.A2 * spp * omega / c2 + n2 * self.K2 * self.A2 * sp / (c2 * c2)
        J[2, 1] = self.A2 * sp / c2
        J[2, 2] = (-d_out - d_in) / c2
        J[3, 2] = d_out
        J[4, 2] = -d_in
        J[5, 1] = i * (motor + omega * dmotor)
        return J

    def begin_segment(self, y, t):
        self.direction = 1 if y[1] >= 0.0 else -1
        sign = 1 if self.phase == RISE else (-1 if self.phase == RETURN else 0)
        self.motion_sign = sign * self.direction
        in_rise = self.phase == RISE
        if self.in_rise and not in_rise:
            self.rise_time += t - self.t_rise_start
        if in_rise and not self.in_rise:
            self.t_rise_start = t
        self.in_rise = in_rise
        return y

    def events(self):
        p = self.p
        located = [
            event(lambda t, y: y[2] - p["p_press"], False, 0, "valve_out"),
            event(lambda t, y: p["p_supply"] - y[2], False, 0, "valve_in"),
            event(lambda t, y: y[2] - p["p_vap"], False, -1, "cavitation"),
        ]
        end = self.phase_start + self.lengths[self.phase]
        start = self.phase_start
        cycle_end = self.phi_cycle_end
        terminal = [event(lambda t, y: y[0] - cycle_end, True, 1, "cycle_end"),
                    event(lambda t, y: y[1], True, 0, "omega")]
        if self.direction > 0:
            terminal.append(event(lambda t, y: y[0] - end, True, 1, "phase_end"))
        else:
            terminal.append(event(lambda t, y: y[0] - start, True, -1, "phase_begin"))
        return terminal, located

    def on_events(self, names, t, y):
        if "phase_end" in names and self.direction > 0:
            self.phase_start += self.lengths[self.phase]
            self.phase = self.next_phase(self.phase, 1)
        elif "phase_begin" in names and self.direction < 0:
            self.phase = self.next_phase(self.phase, -1)
            self.phase_start -= self.lengths[self.phase]
        if "cycle_end" in names:
            self.done = True
        return self.begin_segment(y, t)


# ---- the run loop: solve_ivp segment by segment, restarted at every terminal event -------------


class Work:
    def __init__(self):
        self.steps = self.nfev = self.njev = self.nlu = self.events = self.restarts = 0

    def add(self, sol):
        self.steps += len(sol.t) - 1
        self.nfev += sol.nfev
        self.njev += sol.njev
        self.nlu += sol.nlu


def run(model, method, rtol, t_from=0.0, y_from=None, t_stop=None, snapshot_times=(), first_step=None, jac=False):
    """Integrate the model's cycle from (t_from, y_from) (default: the cycle's start) until it ends
    or until t_stop, with the model's analytic Jacobian when jac (else SciPy's finite
    differences). Returns (t, y, work, snapshots): snapshots are (t, y, model copy) taken at
    snapshot_times (the integration is stopped and restarted there)."""
    if y_from is None:
        y = model.initial()
        t = 0.0
    else:
        t, y = t_from, y_from.copy()
    atol = rtol * model.scales()
    t_end = t + model.p["t_max"] if t_stop is None else t_stop
    pending = sorted(ts for ts in snapshot_times if ts > t)
    snapshots, work = [], Work()
    while not model.done and t < t_end:
        terminal, located = model.events()
        t_seg = min([t_end] + pending[:1])
        options = dict(jac=model.jac) if jac else {}
        sol = solve_ivp(model.rhs, (t, t_seg), y, method=method, rtol=rtol, atol=atol,
                        events=terminal + located, first_step=first_step, **options)
        work.add(sol)
        if sol.status < 0:
            raise RuntimeError("%s %s rtol %g: %s at t = %g" % (model.name, method, rtol, sol.message, t))
        work.events += sum(len(te) for te in sol.t_events)
        if len(sol.t_events[len(terminal) + 2]) > 0:
            model.cavitation = True
        t, y = sol.t[-1], sol.y[:, -1].copy()
        if sol.status == 1:
            # every terminal event at this instant (solve_ivp reports only the first of several
            # simultaneous ones, e.g. the cam's last phase end and the cycle end)
            names = [ev.__name__ for k, ev in enumerate(terminal)
                     if (len(sol.t_events[k]) > 0 and sol.t_events[k][-1] == t) or abs(ev(t, y)) <= 1e-12]
            y = model.on_events(names, t, y)
            work.restarts += 1
        elif pending and t >= pending[0]:
            snapshots.append((t, y.copy(), copy.deepcopy(model)))
            pending.pop(0)
    return t, y, work, snapshots


def figures(model, t, y):
    """duration and v_delivered of a cycle from t = 0."""
    return t, y[6] if model.name == "hydraulic" else y[3]


def make(drive):
    p = default_params(drive)
    return Hydraulic(p) if drive == "hydraulic" else Cam(p)


# ---- the C side: libdose and CVODE rows from build/bench/stiff --tsv ------------------------------


def read_c_rows(text, settings=None):
    """The rows of build/bench/stiff --tsv; the settings cvode-best picked go to settings."""
    refs, rows = {}, []
    for line in text.splitlines():
        f = line.split("\t")
        if f[0] == "best" and settings is not None:
            settings.append("%s rtol %s: %s" % (f[1], f[2], f[3]))
        elif f[0] == "ref":
            refs[f[1]] = (float(f[2]), float(f[3]))
        elif f[0] == "fail":
            rows.append(dict(drive=f[1], solver=f[2], rtol=float(f[3]), cps=None, steps=None, rejected=None,
                             nfev=None, njac=None, nlu=None, events=None, duration=None, v_delivered=None,
                             failed=True))
        elif f[0] == "row":
            rows.append(dict(drive=f[1], solver=f[2], rtol=float(f[3]), cps=float(f[4]), steps=int(f[5]),
                             rejected=int(f[6]), nfev=int(f[7]), njac=int(f[8]), nlu=int(f[9]),
                             events=int(f[10]), duration=float(f[11]), v_delivered=float(f[12])))
    return refs, rows


def check_jacobians():
    """The analytic Jacobians against central differences at states along a Radau cycle."""
    for drive in ("hydraulic", "cam"):
        worst = 0.0
        for ts, ys, ms in run(make(drive), "Radau", 1e-6, snapshot_times=[0.05, 0.2, 0.4])[3]:
            J, Jn = ms.jac(ts, ys), np.zeros((len(ys), len(ys)))
            for j in range(len(ys)):
                h = 1e-7 * max(abs(ys[j]), 1e-3 * ms.scales()[j])
                yp, ym = ys.copy(), ys.copy()
                yp[j] += h
                ym[j] -= h
                Jn[:, j] = (ms.rhs(ts, yp) - ms.rhs(ts, ym)) / (2.0 * h)
            worst = max(worst, (np.abs(J - Jn) / (np.abs(Jn).max(axis=1, keepdims=True) + 1e-300)).max())
        print("check %-9s: analytic Jacobian against central differences at 3 states: %.1e of the row's largest"
              % (drive, worst))
        if not worst < 1e-5:
            sys.exit("the %s Jacobian of this script does not match its right-hand side" % drive)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=3, help="timing trials, the best is kept")
    ap.add_argument("--build", help="the build directory holding bench/stiff (default: build/ of the project)")
    ap.add_argument("--no-c", action="store_true", help="SciPy only: do not run build/bench/stiff")
    ap.add_argument("--c-tsv", help="read build/bench/stiff --tsv output from this file instead")
    ap.add_argument("--quick", action="store_true", help="fewer tolerances and windows (a smoke test)")
    ap.add_argument("--markdown", action="store_true", help="print the table in Markdown (for bench/README.md)")
    args = ap.parse_args()
    # SciPy's finite-difference Jacobian (num_jac) overflows its step factors near the cam's
    # closing valves (sqrt law) and says so on every call; the results are not affected.
    warnings.filterwarnings("ignore", category=RuntimeWarning, module="scipy")
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

    refs, c_rows, best_settings = {}, [], []
    if args.c_tsv:
        with open(args.c_tsv) as f:
            refs, c_rows = read_c_rows(f.read(), best_settings)
    elif not args.no_c:
        exe = os.path.join(args.build or os.path.join(root, "build"), "bench", "stiff")
        if not os.access(exe, os.X_OK):
            sys.exit("%s not found: run `make bench` first (or pass --no-c)" % os.path.relpath(exe))
        print("running %s --tsv --repeat %d ..." % (os.path.relpath(exe), args.repeat), flush=True)
        out = subprocess.run([exe, "--tsv", "--repeat", str(args.repeat)], check=True, stdout=subprocess.PIPE,
                             universal_newlines=True).stdout
        refs, c_rows = read_c_rows(out, best_settings)

    print("SciPy %s, NumPy %s, Python %s" % (scipy.__version__, np.__version__, sys.version.split()[0]))
    check_jacobians()
    radau_rtols = [1e-4, 1e-6] if args.quick else [1e-4, 1e-5, 1e-6, 1e-7, 1e-8]
    n_windows, window_fraction = (3, 0.01) if args.quick else (8, 0.01)
    # the jobs: (drive, solver, rtol, function); Radau runs whole cycles, RK45 the windows
    jobs = []
    windows = {}
    for drive in ("hydraulic", "cam"):
        for rtol in radau_rtols:
            jobs.append((drive, "radau", rtol, lambda drive=drive, rtol=rtol: run(make(drive), "Radau", rtol)))
            jobs.append((drive, "radau-j", rtol,
                         lambda drive=drive, rtol=rtol: run(make(drive), "Radau", rtol, jac=True)))
        # RK45 over windows spread evenly across the cycle, each started from the state of a
        # tight Radau run at that instant
        t_cycle = run(make(drive), "Radau", 1e-8)[0]
        window = window_fraction * t_cycle
        starts = [(k + 0.5) * t_cycle / n_windows - window / 2 for k in range(n_windows)]
        snaps = run(make(drive), "Radau", 1e-8, snapshot_times=starts)[3]
        windows[drive] = (t_cycle, len(snaps))

        def rk45_windows(snaps=snaps, window=window, rtol=None):
            work, span = Work(), 0.0
            for ts, ys, ms in snaps:
                t_end, _, w, _ = run(copy.deepcopy(ms), "RK45", rtol, t_from=ts, y_from=ys, t_stop=ts + window)
                span += t_end - ts
                for k in ("steps", "nfev", "events"):
                    setattr(work, k, getattr(work, k) + getattr(w, k))
            return work, span
        for rtol in (1e-6,) if args.quick else (1e-4, 1e-6):
            jobs.append((drive, "rk45", rtol, lambda f=rk45_windows, rtol=rtol: f(rtol=rtol)))

    # timing trials interleaved over the jobs (a run longer than 2 s is not repeated)
    best, results = [math.inf] * len(jobs), [None] * len(jobs)
    for trial in range(args.repeat):
        for j, (drive, solver, rtol, fn) in enumerate(jobs):
            if trial > 0 and best[j] > 2.0:
                continue
            t0 = time.process_time()
            results[j] = fn()
            best[j] = min(best[j], time.process_time() - t0)
            if trial == 0:
                print("  %-9s scipy %-7s rtol %.0e: %.3f s" % (drive, solver, rtol, best[j]), flush=True)

    py_rows = []
    for j, (drive, solver, rtol, _) in enumerate(jobs):
        seconds = best[j]
        if solver in ("radau", "radau-j"):
            t, y, work, _ = results[j]
            duration, v_delivered = figures(make(drive), t, y)
            py_rows.append(dict(drive=drive, solver=solver, rtol=rtol, cps=1.0 / seconds, steps=work.steps,
                                rejected=None, nfev=work.nfev, njac=work.njev, nlu=work.nlu,
                                events=work.events, duration=duration, v_delivered=v_delivered, scaled=False))
        else:
            work, span = results[j]
            t_cycle, n_snaps = windows[drive]
            scale = t_cycle / span
            py_rows.append(dict(drive=drive, solver="rk45", rtol=rtol, cps=1.0 / (seconds * scale),
                                steps=int(work.steps * scale), rejected=None, nfev=int(work.nfev * scale),
                                njac=0, nlu=0, events=None, duration=None, v_delivered=None, scaled=True))
            print("  %-9s scipy rk45  rtol %.0e: %d windows covering %.1f%% of the cycle: %.3f s, %d steps"
                  " -> %.1f s/cycle scaled" % (drive, rtol, n_snaps, 100 * span / t_cycle, seconds, work.steps,
                                               seconds * scale))

    rows = c_rows + py_rows
    ref_name = "libdose DOPRI5, rtol 1e-10"
    if not refs:
        ref_name = "SciPy Radau, rtol 1e-8"
        print("\n(no libdose reference: errors are against SciPy Radau rtol 1e-8)")
        for drive in ("hydraulic", "cam"):
            t, y, _, _ = run(make(drive), "Radau", 1e-8)
            refs[drive] = figures(make(drive), t, y)
    for r in rows:
        ref = refs[r["drive"]]
        if r["duration"] is None:
            r["err_dur"] = r["err_vdel"] = r["err"] = None
        else:
            r["err_dur"] = abs(r["duration"] / ref[0] - 1.0)
            r["err_vdel"] = abs(r["v_delivered"] / ref[1] - 1.0)
            r["err"] = max(r["err_dur"], r["err_vdel"])

    fmt_e = lambda x: "%.1e" % x if x is not None else "n/a"
    fmt_i = lambda x: "%d" % x if x is not None else "-"
    print("\nOne default cycle per drive; errors relative to the reference (%s)." % ref_name)
    print("rk45*: timed over %d windows (%.0f%% of the cycle in all) and scaled to the whole cycle; no error."
          % (n_windows, 100 * n_windows * window_fraction))
    for drive in ("hydraulic", "cam"):
        if drive in refs:
            print("%-9s reference: duration %.10f s, v_delivered %.8e m^3" % (drive, refs[drive][0], refs[drive][1]))
    # the table: one row per run; the last column is libdose Rodas5P's (the default's) cycles/s at
    # the same rtol over the row's
    head = ["drive", "solver", "rtol", "cycles/s", "steps", "rejected", "nfev", "njac", "nLU", "events",
            "err_vdel", "err_dur", "rodas5p/this"]
    widths = [9, 10, 6, 10, 8, 8, 9, 6, 6, 6, 8, 8, 12]

    def line(cells):
        if args.markdown:
            return "| " + " | ".join(cells) + " |"
        return " ".join(c.ljust(w) if k < 2 else c.rjust(w) for k, (c, w) in enumerate(zip(cells, widths)))
    print()
    print(line(head))
    if args.markdown:
        print("|" + "|".join("---" if k < 2 else "---:" for k in range(len(head))) + "|")
    order = {"dopri5": 0, "rodas4": 1, "rodas5p": 2, "cvode": 3, "cvode-t": 4, "cvode-j": 5, "cvode-best": 6,
             "radau": 7, "radau-j": 8, "rk45": 9}
    for drive in ("hydraulic", "cam"):
        for r in sorted((r for r in rows if r["drive"] == drive), key=lambda r: (order.get(r["solver"], 9), -r["rtol"])):
            name = r["solver"] + ("*" if r.get("scaled") else "")
            if r.get("failed"):
                print(line([drive, name, "%.0e" % r["rtol"], "failed"] + [""] * (len(head) - 4)))
                continue
            ro = [x for x in rows if x["drive"] == drive and x["solver"] == "rodas5p" and x["rtol"] == r["rtol"]]
            ratio = "%.3gx" % (ro[0]["cps"] / r["cps"]) if ro and r["solver"] != "rodas5p" else ""
            print(line([drive, name, "%.0e" % r["rtol"], "%.4g" % r["cps"], fmt_i(r["steps"]), fmt_i(r["rejected"]),
                        fmt_i(r["nfev"]), fmt_i(r["njac"]), fmt_i(r["nlu"]), fmt_i(r["events"]), fmt_e(r["err_vdel"]),
                        fmt_e(r["err_dur"]), ratio]))

    # Ratios: each libdose stiff method at each rtol against the fastest run of each other solver
    # that is at least as accurate (max of both errors), and against the same rtol.
    if best_settings:
        print("\ncvode-best's settings (the fastest of its grid per drive and rtol):")
        for line in best_settings:
            print("  " + line)
    for stiff in ("rodas4", "rodas5p"):
        ratios_and_targets(rows, stiff)

    # Do the Python model and libdose agree? (Radau at its tightest tolerance against the reference)
    print()
    for drive in ("hydraulic", "cam") if c_rows else ():
        tight = min((r for r in py_rows if r["drive"] == drive and r["solver"] == "radau"), key=lambda r: r["rtol"])
        print("check %-9s: SciPy Radau rtol %.0e duration %.7f s, dose %.5f mL; libdose reference %.7f s, "
              "%.5f mL: agree to %.1e" % (drive, tight["rtol"], tight["duration"], tight["v_delivered"] * 1e6,
                                          refs[drive][0], refs[drive][1] * 1e6, tight["err"]))


def ratios_and_targets(rows, stiff):
    """The ratios of one libdose stiff method over the others, and the issue's targets."""
    print("\nratios: libdose %s cycles/s over the other's; 'matched' = the other's fastest run whose" % stiff)
    print("error max(err_vdel, err_dur) is at most %s's (the rtol it needed in brackets)" % stiff)
    others = [s for s in ("dopri5", "rodas4", "rodas5p", "cvode", "cvode-t", "cvode-j", "cvode-best", "radau",
                          "radau-j")
              if s != stiff and any(r["solver"] == s for r in rows)]
    for drive in ("hydraulic", "cam"):
        for ro in sorted((r for r in rows if r["drive"] == drive and r["solver"] == stiff), key=lambda r: -r["rtol"]):
            parts = []
            for s in others:
                cand = [r for r in rows if r["drive"] == drive and r["solver"] == s]
                same = [r for r in cand if r["rtol"] == ro["rtol"] and r["cps"] is not None]
                match = [r for r in cand if r["err"] is not None and r["err"] <= ro["err"]]
                text = "%s %s same" % (s, "%.1fx" % (ro["cps"] / same[0]["cps"]) if same else "-")
                if match:
                    best = max(match, key=lambda r: r["cps"])
                    text += ", %.1fx matched (%.0e)" % (ro["cps"] / best["cps"], best["rtol"])
                else:
                    text += ", none as accurate"
                parts.append(text)
            rk = [r for r in rows if r["drive"] == drive and r["solver"] == "rk45" and r["rtol"] == ro["rtol"]]
            if rk:
                parts.append("rk45* %.0fx same" % (ro["cps"] / rk[0]["cps"]))
            print("%-9s %s %.0e (err %.1e): %s" % (drive, stiff, ro["rtol"], ro["err"], "; ".join(parts)))

    # The targets: the default hydraulic cycle, the libdose stiff method at rtol 1e-6.
    ro = [r for r in rows if r["drive"] == "hydraulic" and r["solver"] == stiff and r["rtol"] == 1e-6]
    if ro:
        ro = ro[0]
        print("\ntargets: default hydraulic cycle, libdose %s at rtol 1e-6 (%.4g cycles/s, error %.1e)"
              % (stiff, ro["cps"], ro["err"]))
        for s, target in (("dopri5", 30.0), ("cvode", 1.5), ("cvode-t", 1.5), ("cvode-j", 1.5), ("cvode-best", 1.5),
                          ("radau", 300.0), ("radau-j", 300.0)):
            cand = [r for r in rows if r["drive"] == "hydraulic" and r["solver"] == s and r["cps"] is not None]
            if not cand:
                continue
            same = [r for r in cand if r["rtol"] == 1e-6]
            match = [r for r in cand if r["err"] is not None and r["err"] <= ro["err"]]
            same_x = ro["cps"] / same[0]["cps"] if same else None
            if match:
                best = max(match, key=lambda r: r["cps"])
                match_x, match_txt = ro["cps"] / best["cps"], "rtol %.0e, error %.1e" % (best["rtol"], best["err"])
            else:
                match_x, match_txt = None, "no run as accurate"
            shown = match_x if match_x is not None else same_x
            print("  vs %-10s >= %5.1fx: %s at the same rtol, %s at matched accuracy (%s): %s" % (
                s, target, "%.1fx" % same_x if same_x else "-", "%.1fx" % match_x if match_x else "-", match_txt,
                "met" if shown is not None and shown >= target else "NOT met"))


if __name__ == "__main__":
    main()
