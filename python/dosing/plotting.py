"""The paper's Figure 7 from simulations: ``dosing.plot(traj)`` -> a matplotlib Figure.

matplotlib is imported only when a figure is drawn, and only its object-oriented API is used
(``matplotlib.figure.Figure``, no pyplot): no GUI backend is touched, figures can be made in
threads and saved with ``fig.savefig("figure7.png")``.
"""

from collections.abc import Mapping

import numpy as np

__all__ = ["plot", "PANELS"]

#: The panels, in the paper's order: (column, scale to the plotted unit, axis label, title).
PANELS = (
    ("omega", 1.0, "rad/s", "driven-shaft speed $\\omega$"),
    ("x", 1e3, "mm", "plunger displacement $x$"),
    ("v", 1e3, "mm/s", "plunger speed $v$"),
    ("p_pow", 1e-6, "MPa", "power-cylinder pressure $p_{pow}$"),
    ("p_disp", 1e-6, "MPa", "dispenser pressure $p_{disp}$"),
    ("flows", 1e6, "mL/s", "flows: delivery $Q_1$, supply $Q_2$"),
    ("motor_torque", 1.0, "N$\\cdot$m", "motor torque $u\\,M_m$"),
)

_COLORS = ("#1f5fa8", "#c8452c", "#2e8b57", "#8e44ad", "#d68910")


def _as_series(result, more, labels):
    from .model import Trajectory
    if isinstance(result, Trajectory):
        items = [result] + list(more)
        names = list(labels) if labels else None
    elif isinstance(result, Mapping):
        items = list(result.values()) + list(more)
        names = list(result.keys())
    else:
        items = list(result) + list(more)
        names = list(labels) if labels else None
    for item in items:
        if not isinstance(item, Trajectory):
            raise TypeError("plot: expected Trajectory objects (Model.simulate), got %r" % (item,))
    if names is None:
        names = ["%s drive" % item.drive for item in items]
        if len(set(names)) < len(names):
            names = ["%s drive (%d)" % (item.drive, k + 1) for k, item in enumerate(items)]
    if len(names) != len(items):
        raise ValueError("plot: %d labels for %d results" % (len(names), len(items)))
    return items, names


def _summary(items, names):
    lines = []
    for item, name in zip(items, names):
        lines.append(name)
        if not item.cycles:
            t = item["t"]
            lines.append("  %.4g s simulated, %d samples" % (t[-1] - t[0] if len(t) else 0.0, item.n))
            continue
        for k, c in enumerate(item.cycles):
            flags = [f for f in ("stalled", "cavitation", "stiff") if getattr(c, f)]
            lines.append("  cycle %d: %.1f ms (delivery %.1f ms), %.3f mL, eff. %.1f %%%s"
                         % (k + 1, c.duration * 1e3, c.forward_duration * 1e3, c.v_delivered * 1e6,
                            100.0 * c.volumetric_efficiency, (" [" + ", ".join(flags) + "]") if flags else ""))
            lines.append("      p_disp max %.2f MPa, torque max %.2f N·m, %.1f W"
                         % (c.p_disp_max * 1e-6, c.motor_torque_max, c.mean_power))
    return "\n".join(lines)


def plot(result, *more, labels=None, title=None, figsize=(12.0, 12.5), dpi=100):
    """The Figure 7 panels of one or more simulations on a shared time axis.

    ``result``: a :class:`~dosing.Trajectory` (from ``Model.simulate``), several (as further
    arguments or a list, with optional ``labels``), or a dict {label: Trajectory}. Panels: shaft
    speed, plunger displacement, plunger speed, power-cylinder pressure (hydraulic drives only),
    dispenser pressure, delivery and supply flows, motor torque; the eighth cell lists each cycle's
    figures. Returns a ``matplotlib.figure.Figure``.
    """
    from matplotlib.figure import Figure

    items, names = _as_series(result, more, labels)
    fig = Figure(figsize=figsize, dpi=dpi, layout="constrained")
    grid = fig.add_gridspec(4, 2)
    axes = []
    for k, (column, scale, unit, panel_title) in enumerate(PANELS):
        ax = fig.add_subplot(grid[k // 2, k % 2], sharex=axes[0] if axes else None)
        axes.append(ax)
        letter = "abcdefg"[k]
        ax.set_title("(%s) %s" % (letter, panel_title), loc="left", fontsize=10.5)
        ax.set_ylabel(unit)
        ax.grid(True, color="#d9d9d9", linewidth=0.6)
        ax.tick_params(labelsize=9)
        for n, (item, name) in enumerate(zip(items, names)):
            color = _COLORS[n % len(_COLORS)]
            t = item["t"]
            if column == "flows":
                ax.plot(t, item["Q1"] * scale, color=color, linewidth=1.3, label="%s: $Q_1$ delivery" % name)
                ax.plot(t, item["Q2"] * scale, color=color, linewidth=1.1, linestyle="--",
                        label="%s: $Q_2$ supply" % name)
            elif column == "p_pow" and item.drive != "hydraulic":
                continue  # a cam drive has no power cylinder
            else:
                ax.plot(t, item[column] * scale, color=color, linewidth=1.3, label=name)
        if column == "p_pow" and not any(item.drive == "hydraulic" for item in items):
            ax.text(0.5, 0.5, "no power cylinder (cam drive)", transform=ax.transAxes,
                    ha="center", va="center", color="#777777")
        if column == "flows":
            ax.legend(fontsize=8, loc="upper right", framealpha=0.85)
    axes[-1].set_xlabel("time t, s")
    axes[-2].set_xlabel("time t, s")
    for ax in axes[:-2]:
        ax.tick_params(labelbottom=False)
    t_end = max((float(np.max(item["t"])) for item in items if item.n), default=1.0)
    t_start = min((float(np.min(item["t"])) for item in items if item.n), default=0.0)
    axes[0].set_xlim(t_start, t_end)
    if len(items) > 1:
        axes[0].legend(fontsize=8.5, loc="lower right", framealpha=0.85)

    info = fig.add_subplot(grid[3, 1])
    info.axis("off")
    info.set_title("(h) cycle figures", loc="left", fontsize=10.5)
    info.text(0.0, 1.0, _summary(items, names), transform=info.transAxes, va="top", ha="left",
              fontsize=8.5, family="monospace")
    fig.suptitle(title or "Dynamic characteristics of the dosing system (after the paper's Figure 7)",
                 fontsize=12.5)
    return fig
