#!/usr/bin/python3
"""A parameter sweep from Python: the geared rotor's bearing stiffness (the paper's
Fig. 11) varied over a grid, a transmission error exciting it, the points run in parallel on the local cores, then the
peak response of each point and the lowest lateral frequency at the same stiffness.

    PYTHONPATH=build/python python3 examples/python/parameter_sweep.py [--duration 0.05] [--jobs 2] [--out DIR]

Each point writes DIR/point_N/{run.csv,record.json} and DIR/summary.csv, exactly as
`flexmech sweep --vary bearing.k=...`; DIR/peak_vs_bearing_k.png plots the result.
"""
import argparse
import os

import numpy as np

import flexmech

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "..", "scenes", "paper_geared_rotor.toml")
STIFFNESSES = [1e6, 1e7, 1e8, 1e9]  # N/m


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--duration", type=float, default=0.05, help="simulated time per point [s]")
    parser.add_argument("--jobs", type=int, default=None, help="parallel runs (default: the cores)")
    parser.add_argument("--out", default="results/python_sweep")
    args = parser.parse_args()

    # The scene as shipped has no transmission error; 90 um (the README's example) excites the
    # mesh at 28 x the speed, so the bearings' stiffness shows in the response.
    scene = flexmech.load(SCENE, {"run.duration": args.duration,
                                  "gear_pairs[0].transmission_error[0].amplitude": 9e-5})
    sweep = scene.sweep({"bearing.k": STIFFNESSES}, args.out, jobs=args.jobs)
    if sweep.exit_code != 0:
        raise SystemExit(f"some points failed: {list(sweep['failure'])}")
    peak = sweep["peak_abs_driven_n5_uy_m"]

    # The modes at each stiffness explain the trend: the lowest lateral frequency rises with k.
    lowest = []
    for k in STIFFNESSES:
        m = scene.copy().override({"bearing.k": k}).modes(count=12)
        lowest.append(next(f for f, t in zip(m.damped_frequency_hz, m.type) if t == "lateral"))
    print("bearing.k [N/m]   peak |uy| at station 11 [m]   lowest lateral mode [Hz]")
    for k, p, f in zip(STIFFNESSES, peak, lowest):
        print(f"{k:15.3g}   {p:27.4e}   {f:24.2f}")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.loglog(STIFFNESSES, peak, "o-")
    ax.set_xlabel("bearing stiffness k [N/m]")
    ax.set_ylabel("peak |uy| at station 11 [m]")
    fig.tight_layout()
    png = os.path.join(args.out, "peak_vs_bearing_k.png")
    fig.savefig(png, dpi=110)
    print(f"wrote {png}")
    return np.asarray(peak)


if __name__ == "__main__":
    main()
