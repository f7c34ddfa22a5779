"""The paper's Figure 7 from simulations: ``dosing.plot(traj)`` -> a matplotlib Figure.

matplotlib is imported only when a figure is drawn, and only its object-oriented API is used
(``matplotlib.figure.Figure``, no pyplot): no GUI backend is touched, figures can be made in
threads and saved with ``fig.savefig("figure7.png")``.
"""

from collections.abc import Mapping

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


def _far_apart(items, column):
    """Two series whose magnitudes differ more than fivefold."""
    import numpy as np
    if len(items) != 2 or not items[0].n or not items[1].n:
        return False
    a, b = (float(np.max(np.abs(item[column]))) for item in items)
    return min(a, b) > 0.0 and max(a, b) / min(a, b) > 5.0


def _pad(ax, values):
    import numpy as np
    low, high = float(np.min(values)), float(np.max(values))
    margin = 0.08 * (high - low) if high > low else max(abs(high) * 0.05, 1e-12)
    ax.set_ylim(low - margin, high + margin)


def plot(result, *more, labels=None, title=None, figsize=(12.0, 12.5), dpi=100):
    """The Figure 7 panels of one or more simulations on a shared time axis.

    ``result``: a :class:`~dosing.Trajectory` (from ``Model.simulate``), several (as further
    arguments or a list, with optional ``labels``), or a dict {label: Trajectory}. Panels: shaft
    speed, plunger displacement, plunger speed, power-cylinder pressure (hydraulic drives only),
    dispenser pressure, delivery and supply flows, motor torque; the eighth cell lists each cycle's
    figures. Returns a ``matplotlib.figure.Figure``.
    """
    import numpy as np
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    items, names = _as_series(result, more, labels)
    colors = [_COLORS[n % len(_COLORS)] for n in range(len(items))]
    fig = Figure(figsize=figsize, dpi=dpi, layout="constrained")
    grid = fig.add_gridspec(4, 2)
    axes = []
    for k, (column, scale, unit, panel_title) in enumerate(PANELS):
        ax = fig.add_subplot(grid[k // 2, k % 2], sharex=axes[0] if axes else None)
        axes.append(ax)
        ax.set_title("(%s) %s" % ("abcdefg"[k], panel_title), loc="left", fontsize=10.5)
        ax.set_ylabel(unit)
        ax.grid(True, color="#d9d9d9", linewidth=0.6)
        ax.tick_params(labelsize=9)
        if column == "flows":
            for item, color in zip(items, colors):
                ax.plot(item["t"], item["Q1"] * scale, color=color, linewidth=1.3)
                ax.plot(item["t"], item["Q2"] * scale, color=color, linewidth=1.1, linestyle="--")
            ax.legend([Line2D([], [], color="#444444", linewidth=1.3),
                       Line2D([], [], color="#444444", linewidth=1.1, linestyle="--")],
                      ["$Q_1$ delivery line", "$Q_2$ supply line"], fontsize=8.5, loc="upper right",
                      framealpha=0.9)
        elif column == "p_pow":
            shown = [(item, color) for item, color in zip(items, colors) if item.drive == "hydraulic"]
            for item, color in shown:
                ax.plot(item["t"], item[column] * scale, color=color, linewidth=1.3)
            if not shown:
                ax.text(0.5, 0.5, "no power cylinder (cam drive)", transform=ax.transAxes,
                        ha="center", va="center", color="#777777")
        elif column == "omega" and _far_apart(items, column):
            # e.g. a pump shaft at ~150 rad/s and a cam shaft at ~10 rad/s: each on its own axis
            ax.plot(items[0]["t"], items[0][column] * scale, color=colors[0], linewidth=1.3)
            ax.set_ylabel(unit, color=colors[0])
            ax.tick_params(axis="y", colors=colors[0])
            twin = ax.twinx()
            twin.plot(items[1]["t"], items[1][column] * scale, color=colors[1], linewidth=1.3)
            twin.set_ylabel(unit, color=colors[1])
            twin.tick_params(axis="y", colors=colors[1], labelsize=9)
            _pad(ax, items[0][column] * scale)
            _pad(twin, items[1][column] * scale)
        else:
            for item, color in zip(items, colors):
                ax.plot(item["t"], item[column] * scale, color=color, linewidth=1.3)
    axes[-1].set_xlabel("time t, s")
    axes[-2].set_xlabel("time t, s")
    for ax in axes[:-2]:
        ax.tick_params(labelbottom=False)
    t_end = max((float(np.max(item["t"])) for item in items if item.n), default=1.0)
    t_start = min((float(np.min(item["t"])) for item in items if item.n), default=0.0)
    axes[0].set_xlim(t_start, t_end)

    info = fig.add_subplot(grid[3, 1])
    info.axis("off")
    info.set_title("(h) cycle figures", loc="left", fontsize=10.5)
    info.text(0.0, 0.97, _summary(items, names), transform=info.transAxes, va="top", ha="left",
              fontsize=8.5, family="monospace")
    info.legend([Line2D([], [], color=color, linewidth=2.0) for color in colors], names,
                loc="lower left", fontsize=9.5, frameon=False, ncol=1)
    fig.suptitle(title or "Dynamic characteristics of the dosing system (after the paper's Figure 7)",
                 fontsize=12.5)
    return fig
