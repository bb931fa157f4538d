#!/usr/bin/python3
"""Plots for flexmech results (CSV in, PNG out). Run with Debian's python3 (matplotlib).
The plots themselves are the flexmech Python package's (plugin/python/flexmech/plots.py).

  flexmech_plot.py timeseries OUT.png RUN.csv[:LABEL] ... [--x time_s] --y COLUMN [--y COLUMN ...]
      one panel per --y column, one curve per run (overlays of several runs)
  flexmech_plot.py spectrum OUT.png RUN.csv[:LABEL] ... [--x time_s] --y COLUMN [--skip SECONDS]
      single-sided amplitude spectrum (Hann window, mean removed) against rad/s
  flexmech_plot.py campbell OUT.png CAMPBELL.csv [--orders 1,28]
      damped frequencies against speed, forward/backward whirl marked, and order lines
      (columns: speed_rad_s, mode, damped_frequency_rad_s, whirl)
  flexmech_plot.py animate OUT.gif FRAMES.pvd [--magnify 1000] [--fps 10]
      GIF of a `flexmech run --vtk` series: side (x-y), plan (x-z) and end (y-z, the
      plane the mechanism moves in) views of every polyline, displacements magnified
      by the stated factor
  flexmech_plot.py stability OUT.png STABILITY_MAP.csv
      logarithmic decrement of each mode against speed (`flexmech campbell`'s
      stability_map.csv); below zero a mode grows (unstable)
  flexmech_plot.py mode-shape OUT.png MODE_SHAPES.csv [--mode 1] [--modes MODES.csv] [--shaft NAME]
      one mode of `flexmech modes` (mode_shapes.csv): the deflected shaft line and the
      orbit at every station, forward/backward whirl marked; prints the whirl it finds
      (and modes.csv's label for the mode with --modes)
  flexmech_plot.py orbit OUT.png RUN.csv --y COLUMN --z COLUMN [--skip SECONDS]
      a station's orbit from a time run (z against y), its sense (forward/backward) printed
"""
import argparse
import csv
import importlib.util
import os
import sys
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")  # the build machines have no display
import matplotlib.pyplot as plt
import numpy as np


def _load_plots():
    """The flexmech package's plot functions (plugin/python/flexmech/plots.py), the one
    implementation of these plots. Loaded from the source tree by path, so that this
    script needs neither the build nor PYTHONPATH; an installed package otherwise."""
    here = os.path.dirname(os.path.abspath(__file__))
    path = os.path.join(here, "..", "plugin", "python", "flexmech", "plots.py")
    if os.path.exists(path):
        spec = importlib.util.spec_from_file_location("flexmech_plots", path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        return module
    from flexmech import plots  # installed package

    return plots


plots = _load_plots()


def read_csv(path):
    """A CSV file as column -> array (numbers) or list (text, e.g. whirl)."""
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(f)]
    if not rows:
        sys.exit(f"flexmech_plot: {path} has no data rows")
    columns = {}
    for name in rows[0]:
        values = [r[name] for r in rows]
        try:
            columns[name] = np.array([float(v) for v in values])
        except ValueError:
            columns[name] = values
    return columns


def runs(specs):
    """RUN.csv[:LABEL] arguments as (label, columns) pairs."""
    result = []
    for spec in specs:
        path, _, label = spec.partition(":")
        result.append((label or path, read_csv(path)))
    return result


def timeseries(args):
    plots.timeseries(runs(args.runs), args.y, x=args.x, out=args.out)


def spectrum(args):
    plots.spectrum(runs(args.runs), args.y, x=args.x, skip=args.skip, out=args.out)


def campbell(args):
    c = read_csv(args.csv)
    for name in ("speed_rad_s", "damped_frequency_rad_s", "mode"):
        if name not in c:
            sys.exit(f"flexmech_plot: {args.csv} has no column '{name}' (columns: {', '.join(c)})")
    whirl = c.get("whirl", ["none"] * len(c["mode"]))
    orders = [float(o) for o in args.orders.split(",") if o]
    plots.campbell((c["speed_rad_s"], c["mode"], c["damped_frequency_rad_s"], whirl), orders=orders, out=args.out)


def stability(args):
    c = read_csv(args.csv)
    modes = sorted(int(n.rsplit("_", 1)[1]) for n in c if n.startswith("log_decrement_"))
    if "speed_rad_s" not in c or not modes:
        sys.exit(f"flexmech_plot: {args.csv} is not a stability map (columns speed_rad_s, log_decrement_K, whirl_K)")
    delta = np.column_stack([c[f"log_decrement_{k}"] for k in modes])
    whirl = None
    if all(f"whirl_{k}" in c for k in modes):
        whirl = np.column_stack([np.asarray(c[f"whirl_{k}"], dtype=object) for k in modes])
    plots.stability_map(c["speed_rad_s"], delta, whirl, out=args.out)
    # |delta| <= 1e-9 is an undamped mode (StabilityMap.h's kNeutralLogDecrement), not a growing one.
    unstable = [(k, s) for k in range(len(modes)) for s, d in zip(c["speed_rad_s"], delta[:, k]) if d < -1e-9]
    if unstable:
        first = min(unstable, key=lambda ks: ks[1])
        print(f"unstable: mode {modes[first[0]]} from {first[1]:g} rad/s on the grid")
    else:
        print("stable: no log decrement below zero (undamped modes: |delta| <= 1e-9)")


def mode_shape(args):
    with open(args.csv, newline="") as f:
        rows = [r for r in csv.DictReader(f) if int(r["mode"]) == args.mode]
    if not rows:
        sys.exit(f"flexmech_plot: {args.csv} has no rows of mode {args.mode}")
    shafts = list(dict.fromkeys(r["shaft"] for r in rows))
    shaft = args.shaft or shafts[0]
    if shaft not in shafts:
        sys.exit(f"flexmech_plot: mode {args.mode} has no shaft '{shaft}' (shafts: {', '.join(shafts)})")
    by_node = {}
    for r in rows:
        if r["shaft"] == shaft and r["dof"] in ("uy", "uz"):
            by_node.setdefault(int(r["node"]), [float(r["station_m"]), 0j, 0j])
            by_node[int(r["node"])][1 if r["dof"] == "uy" else 2] = complex(float(r["real"]), float(r["imag"]))
    if not by_node:
        sys.exit(f"flexmech_plot: mode {args.mode} of shaft '{shaft}' has no lateral (uy, uz) coordinates")
    nodes = sorted(by_node)
    stations = [by_node[n][0] for n in nodes]
    v = [by_node[n][1] for n in nodes]
    w = [by_node[n][2] for n in nodes]
    label = ""
    if args.modes:
        for r in csv.DictReader(open(args.modes, newline="")):
            if int(r["mode"]) == args.mode:
                label = r["whirl"]
                title = f"mode {args.mode}: {float(r['damped_frequency_hz']):.5g} Hz, {label} whirl (modes.csv)"
                break
    else:
        title = f"mode {args.mode}"
    _, directions = plots.mode_shape(stations, v, w, title=f"{title}, shaft {shaft}", out=args.out)
    forward, backward = directions.count(1), directions.count(-1)
    found = "forward" if forward > backward else "backward" if backward > forward else "none"
    print(f"mode {args.mode} shaft {shaft}: {found} whirl ({forward} stations forward, {backward} backward of "
          f"{len(directions)})" + (f"; modes.csv: {label}" if label else ""))


def orbit(args):
    c = read_csv(args.run)
    t = c.get("time_s")
    for name in (args.y, args.z):
        if name not in c:
            sys.exit(f"flexmech_plot: {args.run} has no column '{name}' (columns: {', '.join(c)})")
    keep = np.ones(len(c[args.y]), dtype=bool) if t is None else np.asarray(t) >= args.skip
    if keep.sum() < 3:
        sys.exit(f"flexmech_plot: fewer than 3 rows after --skip {args.skip} s")
    _, d = plots.orbit(c[args.y][keep], c[args.z][keep], label=f"{args.y} / {args.z}", out=args.out)
    print(f"orbit {args.y} / {args.z}: {plots._DIRECTION[d]} whirl")


def read_vtp(path):
    """Points, the displacements a picture magnifies and polylines (lists of point
    indices) of a .vtp file. The displacements are the "elastic" array (the elastic
    deflection from each body's rigid reference motion, VtkSeriesWriter.h) when the
    file has it, so the rod's rigid rocking is drawn true to scale; older files have
    only "displacement" (from the first frame)."""
    root = ET.parse(path).getroot()
    arrays = {}
    for a in root.iter("DataArray"):
        arrays.setdefault(a.get("Name") or "Points", np.array(a.text.split(), dtype=float))
    points = arrays["Points"].reshape(-1, 3)
    disp = arrays.get("elastic", arrays.get("displacement", np.zeros(points.size))).reshape(-1, 3)
    conn = arrays["connectivity"].astype(int)
    offsets = arrays["offsets"].astype(int)
    lines, start = [], 0
    for end in offsets:
        lines.append(conn[start:end])
        start = end
    return points, disp, lines


# The GIF's views: (title, horizontal coordinate, vertical coordinate) with 0, 1, 2
# for x, y, z: side x-y, plan x-z, and the end view y-z, the plane the quick-return
# mechanism moves in.
VIEWS = (("side (x-y)", 0, 1), ("plan (x-z)", 0, 2), ("end (y-z)", 1, 2))


def drawn_points(points, disp, magnify):
    """Where the GIF draws each point: the rigid reference p - d true to scale plus the
    magnified deflection, p - d + magnify d (d: read_vtp's displacements)."""
    return points - disp + magnify * disp


def animate(args):
    from matplotlib.animation import FuncAnimation, PillowWriter

    index = ET.parse(args.pvd).getroot()
    base = os.path.dirname(os.path.abspath(args.pvd))
    frames = [(float(d.get("timestep")), os.path.join(base, d.get("file"))) for d in index.iter("DataSet")]
    if not frames:
        sys.exit(f"flexmech_plot: {args.pvd} lists no frames")
    data = [(t, *read_vtp(f)) for t, f in frames]
    fig = plt.figure(figsize=(10, 6))
    side = fig.add_subplot(2, 2, 1)
    plan = fig.add_subplot(2, 2, 3, sharex=side)
    end = fig.add_subplot(1, 2, 2)
    all_ref = np.vstack([p - d for _, p, d, _ in data])
    all_mag = np.vstack([drawn_points(p, d, args.magnify) for _, p, d, _ in data])
    span = np.vstack([all_ref, all_mag])
    pad = 0.05 * (np.ptp(span, axis=0) + 1e-9)
    curves = []
    views = tuple((ax, h, k) for ax, (_, h, k) in zip((side, plan, end), VIEWS))
    for (ax, h, k), (name, _, _) in zip(views, VIEWS):
        ax.set_title(name, fontsize=9)
        ax.set_xlim(span[:, h].min() - pad[h], span[:, h].max() + pad[h])
        ax.set_ylim(span[:, k].min() - pad[k], span[:, k].max() + pad[k])
        ax.set_xlabel("xyz"[h] + " [m]")
        ax.set_ylabel("xyz"[k] + " [m]")
        curves.append([ax.plot([], [], "o-", markersize=3)[0] for _ in data[0][3]])
    end.set_aspect("equal", adjustable="datalim")
    title = fig.suptitle("")

    def draw(i):
        t, points, disp, lines = data[i]
        shown = drawn_points(points, disp, args.magnify)
        for ax_curves, (_, h, k) in zip(curves, views):
            for curve, line in zip(ax_curves, lines):
                curve.set_data(shown[line, h], shown[line, k])
        title.set_text(f"t = {t:.4f} s, displacements x {args.magnify:g}")
        return [c for cs in curves for c in cs] + [title]

    FuncAnimation(fig, draw, frames=len(data), blit=False).save(args.out, writer=PillowWriter(fps=args.fps))
    return fig


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    for name in ("timeseries", "spectrum"):
        p = sub.add_parser(name)
        p.add_argument("out")
        p.add_argument("runs", nargs="+")
        p.add_argument("--x", default="time_s")
        p.add_argument("--y", action="append", required=True)
        if name == "spectrum":
            p.add_argument("--skip", type=float, default=0.0, help="seconds of transient to drop")
    p = sub.add_parser("animate")
    p.add_argument("out")
    p.add_argument("pvd")
    p.add_argument("--magnify", type=float, default=1000.0)
    p.add_argument("--fps", type=int, default=10)
    p = sub.add_parser("campbell")
    p.add_argument("out")
    p.add_argument("csv")
    p.add_argument("--orders", default="1")
    p = sub.add_parser("stability")
    p.add_argument("out")
    p.add_argument("csv")
    p = sub.add_parser("mode-shape")
    p.add_argument("out")
    p.add_argument("csv")
    p.add_argument("--mode", type=int, default=1)
    p.add_argument("--modes", help="modes.csv of the same run, for its whirl label and frequency")
    p.add_argument("--shaft")
    p = sub.add_parser("orbit")
    p.add_argument("out")
    p.add_argument("run")
    p.add_argument("--y", required=True)
    p.add_argument("--z", required=True)
    p.add_argument("--skip", type=float, default=0.0, help="seconds of transient to drop")
    args = parser.parse_args(argv)
    commands = {"timeseries": timeseries, "spectrum": spectrum, "campbell": campbell, "animate": animate,
                "stability": stability, "mode-shape": mode_shape, "orbit": orbit}
    try:
        commands[args.command](args)
    except (plots.MissingColumn, ValueError) as e:
        sys.exit(f"flexmech_plot: {e}")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main(sys.argv[1:])
