"""Plots of flexmech results on matplotlib: time series, spectra, Campbell diagrams
and mode shapes. The one implementation: examples/flexmech_plot.py (CSV in, PNG out)
calls these functions too.

This file needs only numpy and matplotlib (not the compiled module), so that the
plot script can load it straight from the source tree. matplotlib is imported when a
function is called, never at `import flexmech`, and no backend is forced here (a
script without a display chooses "Agg" itself, as flexmech_plot.py does).

Every function returns the matplotlib Figure; `out`, if given, is a file the figure
is saved to (PNG at 110 dpi, the format by the name's extension).
"""
import numpy as np


class MissingColumn(KeyError):
    """A column a plot asked for is not in a run."""

    def __str__(self):
        return self.args[0]


def _column(columns, name, label):
    """One column of a run: any mapping of name -> values (a RunResult, a dict of arrays)."""
    try:
        return np.asarray(columns[name], dtype=float)
    except (KeyError, IndexError):
        names = list(columns.keys())
        raise MissingColumn(f"{label} has no column '{name}' (columns: {', '.join(names)})") from None


def _finish(fig, out):
    fig.tight_layout()
    if out is not None:
        fig.savefig(out, dpi=110)
    return fig


def _runs(runs):
    """[(label, columns), ...] from one run, a list of runs, or (label, run) pairs."""
    if hasattr(runs, "keys"):
        return [("run", runs)]
    result = []
    for i, r in enumerate(runs):
        if isinstance(r, tuple):
            result.append(r)
        else:
            result.append((f"run {i + 1}", r))
    return result


def timeseries(runs, y, x="time_s", out=None):
    """One panel per column in `y` (a name or a list), one curve per run.

    runs: a RunResult (or any mapping of column -> array), a list of them, or a list of
    (label, run) pairs for the legend. x: the abscissa column (time_s [s])."""
    import matplotlib.pyplot as plt

    ys = [y] if isinstance(y, str) else list(y)
    fig, axes = plt.subplots(len(ys), 1, figsize=(8, 2.6 * len(ys)), sharex=True, squeeze=False)
    for label, columns in _runs(runs):
        xs = _column(columns, x, label)
        for ax, name in zip(axes[:, 0], ys):
            ax.plot(xs, _column(columns, name, label), label=label, linewidth=1)
            ax.set_ylabel(name)
    axes[-1, 0].set_xlabel(x)
    axes[0, 0].legend(fontsize=8)
    return _finish(fig, out)


def amplitude_spectrum(t, y):
    """Single-sided amplitude spectrum of y(t) (Hann window, mean removed, uniform t [s]).
    Returns (omega [rad/s], amplitude [unit of y]) without the zero frequency."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if len(t) < 8:
        raise ValueError("too few samples for a spectrum (at least 8)")
    dt = np.mean(np.diff(t))
    w = np.hanning(len(y))
    amp = 2 * np.abs(np.fft.rfft((y - y.mean()) * w)) / w.sum()
    omega = 2 * np.pi * np.fft.rfftfreq(len(y), dt)
    return omega[1:], amp[1:]


def spectrum(runs, y, x="time_s", skip=0.0, out=None):
    """Amplitude spectra (log scale) of the columns `y` of each run against rad/s;
    skip: seconds of transient left out at the start."""
    import matplotlib.pyplot as plt

    ys = [y] if isinstance(y, str) else list(y)
    fig, ax = plt.subplots(figsize=(8, 3.5))
    for label, columns in _runs(runs):
        t = _column(columns, x, label)
        keep = t >= t[0] + skip
        for name in ys:
            if keep.sum() < 8:
                raise ValueError(f"{label}: too few samples after skipping {skip} s")
            omega, amp = amplitude_spectrum(t[keep], _column(columns, name, label)[keep])
            ax.semilogy(omega, amp, label=f"{label} {name}", linewidth=1)
    ax.set_xlabel("frequency [rad/s]")
    ax.set_ylabel("amplitude")
    ax.legend(fontsize=8)
    return _finish(fig, out)


def campbell(diagram, orders=(1,), out=None):
    """Damped frequencies against speed, forward/backward whirl marked, and the order
    lines order x speed.

    diagram: a flexmech.Campbell, or (speed [rad/s], mode, frequency [rad/s], whirl)
    sequences with one entry per speed and mode (campbell.csv's rows)."""
    import matplotlib.pyplot as plt

    if hasattr(diagram, "long_form"):
        diagram = diagram.long_form()
    speed, mode, freq, whirl = diagram
    speed = np.asarray(speed, dtype=float)
    freq = np.asarray(freq, dtype=float)
    mode = np.asarray(mode).astype(int)
    fig, ax = plt.subplots(figsize=(7, 5))
    for m in sorted(set(mode)):
        sel = mode == m
        ax.plot(speed[sel], freq[sel], color="0.5", linewidth=0.8)
    style = {"forward": ("^", "tab:red"), "backward": ("v", "tab:blue"), "none": ("o", "0.3")}
    for kind, (marker, color) in style.items():
        sel = np.array([w == kind for w in whirl])
        if sel.any():
            ax.scatter(speed[sel], freq[sel], marker=marker, s=10, color=color, label=kind)
    top = freq.max() if len(freq) else 1
    for order in [float(o) for o in orders]:
        ax.plot(speed, order * speed, "k--", linewidth=0.8)
        # label where the line leaves the plot: the right edge or the top
        x_end = min(speed.max(), top * 1.05 / order) if order > 0 else speed.max()
        ax.annotate(f"{order:g}x", (x_end, order * x_end), fontsize=8, ha="right", va="bottom")
    ax.set_ylim(0, top * 1.05)
    ax.set_xlabel("speed [rad/s]")
    ax.set_ylabel("damped natural frequency [rad/s]")
    ax.legend(fontsize=8)
    return _finish(fig, out)


def mode_shapes(modes, which=None, out=None):
    """Lateral mode shapes of a rotor scene's modes (flexmech.Modes): the real part of
    the y (Uy) and z (Uz) deflections at each node, one panel per shaft, one curve per
    mode (`which`: mode indices, 0-based; default the first four)."""
    import matplotlib.pyplot as plt

    coords = getattr(modes, "coordinates", [])
    if not coords:
        raise ValueError("mode shapes need a rotor scene's modes (node coordinates); this one has none")
    which = list(range(min(4, len(modes)))) if which is None else list(which)
    shafts = sorted({s for s, _, _ in coords if s >= 0})
    fig, axes = plt.subplots(len(shafts), 1, figsize=(8, 2.8 * len(shafts)), squeeze=False)
    for ax, shaft in zip(axes[:, 0], shafts):
        for k in which:
            shape = modes.shapes[k]
            for dof, style, name in ((1, "-", "y"), (2, "--", "z")):
                cols = [(n, i) for i, (s, n, d) in enumerate(coords) if s == shaft and d == dof]
                if not cols:
                    continue
                cols.sort()
                ax.plot([n for n, _ in cols], [shape[i].real for _, i in cols], style, marker="o", markersize=3,
                        label=f"mode {k + 1} {name} ({modes.damped_frequency_hz[k]:.4g} Hz, {modes.whirl[k]})")
        ax.set_title(f"shaft {shaft}", fontsize=9)
        ax.set_xlabel("node")
        ax.set_ylabel("deflection (largest entry 1)")
        ax.legend(fontsize=7)
    return _finish(fig, out)


def stability_map(speed, log_decrements, whirl=None, out=None):
    """Logarithmic decrement of each mode against speed (campbell's stability_map.csv):
    negative below the zero line is a growing, unstable mode (StabilityMap.h).

    speed: [rad/s], n speeds; log_decrements: n x modes (columns = modes sorted by damped
    frequency, as campbell sorts them); whirl: the same shape of labels, or None."""
    import matplotlib.pyplot as plt

    speed = np.asarray(speed, dtype=float)
    delta = np.asarray(log_decrements, dtype=float).reshape(len(speed), -1)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    style = {"forward": ("^", "tab:red"), "backward": ("v", "tab:blue"), "none": ("o", "0.3")}
    shown = np.where(np.isfinite(delta), delta, np.nan)
    labels = None if whirl is None else np.asarray(whirl, dtype=object).reshape(delta.shape)
    for k in range(delta.shape[1]):
        # Sorted by frequency, a column may pass from one mode to another where
        # forward and backward whirl swap places: no line across a change of whirl.
        for j in range(1, len(speed)):
            if labels is None or labels[j, k] == labels[j - 1, k]:
                ax.plot(speed[j - 1:j + 1], shown[j - 1:j + 1, k], color="0.5", linewidth=0.8)
        ax.annotate(f"{k + 1}", (speed[-1], shown[-1, k]), fontsize=7, ha="left", va="center")
    if labels is not None:
        for kind, (marker, color) in style.items():
            sel = labels == kind
            if sel.any():
                ax.scatter(np.broadcast_to(speed[:, None], delta.shape)[sel], shown[sel], marker=marker, s=10,
                           color=color, label=kind)
        ax.legend(fontsize=8)
    ax.axhline(0, color="k", linewidth=1)
    low = np.nanmin(shown) if np.isfinite(shown).any() else -1
    if low < -1e-9:  # below the neutral band of undamped modes (StabilityMap.h)
        ax.axhspan(low * 1.1, 0, color="tab:red", alpha=0.08)
        ax.annotate("unstable", (speed[0], low), fontsize=8, va="bottom")
    ax.set_xlabel("speed [rad/s]")
    ax.set_ylabel("logarithmic decrement")
    return _finish(fig, out)


def whirl_direction(v, w):
    """+1 forward, -1 backward, 0 neither: the sense of the orbit Re([v, w] e^{i wt}) of a
    complex (v, w) pair, forward when it turns from +y towards +z (the sense of a spin
    about +x), i.e. Im(conj(v) w) < 0 (ModalSolver.h's rule, station by station)."""
    s = float(np.imag(np.conj(v) * w))
    scale = abs(v) ** 2 + abs(w) ** 2
    if scale == 0 or abs(s) <= 1e-6 * scale:
        return 0
    return 1 if s < 0 else -1


def orbit_direction(y, z):
    """+1 forward (turning from +y towards +z: the signed area of the y-z orbit is
    positive), -1 backward, 0 for a straight line, from sampled y(t), z(t)."""
    y = np.asarray(y, dtype=float) - np.mean(y)
    z = np.asarray(z, dtype=float) - np.mean(z)
    area = 0.5 * np.sum(y[:-1] * z[1:] - y[1:] * z[:-1])
    scale = np.ptp(y) * np.ptp(z) + 1e-300
    if abs(area) <= 1e-6 * scale:
        return 0
    return 1 if area > 0 else -1


_DIRECTION = {1: "forward", -1: "backward", 0: "none"}


def mode_shape(stations, v, w, title="", out=None):
    """One mode of a rotor: the deflected shaft line (the real part of V and W at phases
    0, 90, 180, 270 deg of a period) and, per station, the orbit Re([V, W] e^{i theta}) in
    the y-z plane, its start marked and its sense (forward or backward whirl) by an
    arrow and the station's label. Returns (figure, [direction per station]), the
    directions as whirl_direction gives them.

    stations [m]; v, w: complex shapes at the stations (modes' mode_shapes.csv)."""
    import matplotlib.pyplot as plt

    x = np.asarray(stations, dtype=float)
    v = np.asarray(v, dtype=complex)
    w = np.asarray(w, dtype=complex)
    theta = np.linspace(0, 2 * np.pi, 73)
    fig = plt.figure(figsize=(9, 6.5))
    line = fig.add_subplot(2, 1, 1)
    for phase, style in ((0, "-"), (np.pi / 2, "--")):
        e = np.exp(1j * phase)
        line.plot(x, (v * e).real, style, color="tab:red", marker="o", markersize=3, label=f"y at {np.degrees(phase):.0f} deg")
        line.plot(x, (w * e).real, style, color="tab:blue", marker="s", markersize=3, label=f"z at {np.degrees(phase):.0f} deg")
    line.set_xlabel("station x [m]")
    line.set_ylabel("deflection (largest entry 1)")
    line.legend(fontsize=7, ncol=2)
    line.set_title(title, fontsize=9)
    orbits = fig.add_subplot(2, 1, 2)
    directions = [whirl_direction(a, b) for a, b in zip(v, w)]
    size = max(np.max(np.abs(v)), np.max(np.abs(w)), 1e-300)
    # Each station's orbit drawn around its station, scaled to a common size
    # (the largest orbit fills a half gap between stations).
    gap = np.min(np.diff(x)) if len(x) > 1 else 1.0
    scale = 0.45 * gap / size
    for xs, a, b, d in zip(x, v, w, directions):
        yy = (a * np.exp(1j * theta)).real * scale
        zz = (b * np.exp(1j * theta)).real * scale
        color = {1: "tab:red", -1: "tab:blue", 0: "0.4"}[d]
        orbits.plot(xs + yy, zz, color=color, linewidth=1)
        orbits.plot(xs + yy[0], zz[0], "o", color=color, markersize=3)
        if d != 0:
            orbits.annotate("", xy=(xs + yy[6], zz[6]), xytext=(xs + yy[3], zz[3]),
                            arrowprops={"arrowstyle": "->", "color": color})
    for d, color in ((1, "tab:red"), (-1, "tab:blue")):
        if d in directions:
            orbits.plot([], [], color=color, label=_DIRECTION[d] + " whirl")
    orbits.set_aspect("equal", adjustable="datalim")
    orbits.set_xlabel("station x [m]; orbit: y to the right, z up (scaled)")
    orbits.set_ylabel("z")
    orbits.legend(fontsize=7)
    return _finish(fig, out), directions


def orbit(y, z, label="", out=None):
    """A station's orbit from a time run (two columns, y and z [m]): z against y, the
    start marked, the sense (forward: from +y towards +z) by arrows and in the title.
    Returns (figure, direction) with direction as orbit_direction gives it."""
    import matplotlib.pyplot as plt

    y = np.asarray(y, dtype=float)
    z = np.asarray(z, dtype=float)
    d = orbit_direction(y, z)
    fig, ax = plt.subplots(figsize=(5.5, 5.5))
    ax.plot(y, z, linewidth=0.8, color="tab:red" if d > 0 else "tab:blue" if d < 0 else "0.3")
    ax.plot(y[0], z[0], "ko", markersize=4, label="start")
    step = max(1, len(y) // 8)
    for i in range(step, len(y) - 1, step):
        ax.annotate("", xy=(y[i + 1], z[i + 1]), xytext=(y[i], z[i]), arrowprops={"arrowstyle": "->"})
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("y [m]")
    ax.set_ylabel("z [m]")
    ax.set_title(f"{label} orbit: {_DIRECTION[d]} whirl", fontsize=9)
    ax.legend(fontsize=7)
    return _finish(fig, out), d
