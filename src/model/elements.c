/* The elements of the dosing system: motor, valves, compliant chambers. */
#include "model/elements.h"

#include <math.h>

/* Kloss: M = 2 M_k s s_k / (s^2 + s_k^2), s = (w0 - w) / w0. Multiplied through by w0^2 it
 * needs one division, not two: M = 2 M_k d a / (d^2 + a^2), d = w0 - w, a = s_k w0. Every
 * right-hand side waits for this torque. */
double dose_motor_kloss(double omega_m, double sync_speed, double breakdown_torque, double critical_slip)
{
    const double lag = sync_speed - omega_m, slip_speed = critical_slip * sync_speed;
    return 2.0 * breakdown_torque * lag * slip_speed / (lag * lag + slip_speed * slip_speed);
}

double dose_valve_flow(double conductance, double dp, double transition_pressure)
{
    if (!(dp > 0.0)) return 0.0;
    if (transition_pressure > 0.0)
        return conductance * dp / sqrt(sqrt(dp * dp + transition_pressure * transition_pressure));
    return conductance * sqrt(dp);
}

double dose_orifice_flow(double conductance, double dp)
{
    return dp >= 0.0 ? conductance * sqrt(dp) : -conductance * sqrt(-dp);
}

double dose_effective_compressibility(double bore, double wall_thickness, double wall_modulus,
                                 double liquid_modulus)
{
    return (1.0 + bore * liquid_modulus / (wall_thickness * wall_modulus)) / liquid_modulus;
}
