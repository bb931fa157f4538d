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
      GIF of a `flexmech run --vtk` series: side (x-y) and plan (x-z) views of every
      polyline, displacements magnified by the stated factor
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


def read_vtp(path):
    """Points, displacements and polylines (lists of point indices) of a .vtp file."""
    root = ET.parse(path).getroot()
    arrays = {}
    for a in root.iter("DataArray"):
        arrays.setdefault(a.get("Name") or "Points", np.array(a.text.split(), dtype=float))
    points = arrays["Points"].reshape(-1, 3)
    disp = arrays.get("displacement", np.zeros(points.size)).reshape(-1, 3)
    conn = arrays["connectivity"].astype(int)
    offsets = arrays["offsets"].astype(int)
    lines, start = [], 0
    for end in offsets:
        lines.append(conn[start:end])
        start = end
    return points, disp, lines


def animate(args):
    from matplotlib.animation import FuncAnimation, PillowWriter

    index = ET.parse(args.pvd).getroot()
    base = os.path.dirname(os.path.abspath(args.pvd))
    frames = [(float(d.get("timestep")), os.path.join(base, d.get("file"))) for d in index.iter("DataSet")]
    if not frames:
        sys.exit(f"flexmech_plot: {args.pvd} lists no frames")
    data = [(t, *read_vtp(f)) for t, f in frames]
    fig, (side, plan) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    all_ref = np.vstack([p - d for _, p, d, _ in data])
    all_mag = np.vstack([p - d + args.magnify * d for _, p, d, _ in data])
    span = np.vstack([all_ref, all_mag])
    pad = 0.05 * (np.ptp(span, axis=0) + 1e-9)
    curves = []
    for ax, k, name in ((side, 1, "y"), (plan, 2, "z")):
        ax.set_xlim(span[:, 0].min() - pad[0], span[:, 0].max() + pad[0])
        ax.set_ylim(span[:, k].min() - pad[k], span[:, k].max() + pad[k])
        ax.set_ylabel(f"{name} [m]")
        curves.append([ax.plot([], [], "o-", markersize=3)[0] for _ in data[0][3]])
    plan.set_xlabel("x [m]")
    title = fig.suptitle("")

    def draw(i):
        t, points, disp, lines = data[i]
        shown = points - disp + args.magnify * disp
        for (ax_curves, k) in ((curves[0], 1), (curves[1], 2)):
            for curve, line in zip(ax_curves, lines):
                curve.set_data(shown[line, 0], shown[line, k])
        title.set_text(f"t = {t:.4f} s, displacements x {args.magnify:g}")
        return [c for cs in curves for c in cs] + [title]

    FuncAnimation(fig, draw, frames=len(data), blit=False).save(args.out, writer=PillowWriter(fps=args.fps))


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
    args = parser.parse_args(argv)
    try:
        {"timeseries": timeseries, "spectrum": spectrum, "campbell": campbell, "animate": animate}[args.command](args)
    except (plots.MissingColumn, ValueError) as e:
        sys.exit(f"flexmech_plot: {e}")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main(sys.argv[1:])
