#!/usr/bin/python3
"""The paper's comparison from Python: the quick-return mechanism driven through the
flexible geared rotor (coupled, paper_coupled.toml) against the same mechanism with its
crank driven at constant speed (uncoupled, paper_uncoupled.toml, Fig. 7).

    PYTHONPATH=build/python python3 examples/python/coupled_vs_uncoupled.py [--duration 0.2] [--out DIR]

Writes DIR/tip_coupled_vs_uncoupled.png (tip v in the paper's rod frame and in the
frame through the displaced pin, tip w) and prints each run's peak tip deflections [m].
The same runs as `bash run.sh main` (which uses the CLI): the numbers are the same.
"""
import argparse
import os

import numpy as np

import flexmech

HERE = os.path.dirname(os.path.abspath(__file__))
SCENES = os.path.join(HERE, "..", "scenes")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--duration", type=float, default=0.2, help="simulated time [s] (the paper's figures: 0.2)")
    parser.add_argument("--out", default="results/python")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)

    runs = []
    for label, name in (("coupled", "paper_coupled.toml"), ("uncoupled", "paper_uncoupled.toml")):
        scene = flexmech.load(os.path.join(SCENES, name), {"run.duration": args.duration})

        next_report = [0.25 * args.duration]

        def progress(t, label=label, next_report=next_report):
            # Called after every output row with the simulated time [s]; returning False
            # would stop the run (rows kept, status "interrupted"). Reports each quarter.
            if t >= next_report[0] * (1 - 1e-9):
                print(f"  {label}: {t:.4f} s of {args.duration} s", flush=True)
                next_report[0] += 0.25 * args.duration
            return True

        result = scene.run(progress=progress)
        if result.status != "completed":
            raise SystemExit(f"{label}: {result.status}: {result.failure}")
        print(f"{label}: {result.rows} rows, {result.statistics['steps_taken']} steps, {result.cpu_time_s:.1f} s CPU")
        for column in ("tip_v_m", "tip_v_pin_m", "tip_w_m"):
            print(f"  peak |{column}| = {np.max(np.abs(result[column])):.4e} {result.units[column]}")
        runs.append((label, result))

    import matplotlib

    matplotlib.use("Agg")
    png = os.path.join(args.out, "tip_coupled_vs_uncoupled.png")
    flexmech.plots.timeseries(runs, ["tip_v_m", "tip_v_pin_m", "tip_w_m"], out=png)
    print(f"wrote {png}")


if __name__ == "__main__":
    main()
