#!/usr/bin/python3
"""Fits cost ~ c n^p to bench_step's Google Benchmark JSON (issue 8) and writes a
table, a JSON record and a log-log plot.

usage: fit_bench.py BENCH.json REPORTDIR
The exponent is fitted by least squares on log(cpu) against log(n) over all
element counts, and over n >= 8 (where the fixed per-system overhead no longer
dominates); Simbody's O(n) articulated-body dynamics should give p ~ 1.
"""
import json
import math
import os
import sys


def fit(ns, ts):
    x = [math.log(n) for n in ns]
    y = [math.log(t) for t in ts]
    mx, my = sum(x) / len(x), sum(y) / len(y)
    p = sum((a - mx) * (b - my) for a, b in zip(x, y)) / sum((a - mx) ** 2 for a in x)
    return p, math.exp(my - p * mx)


def main(bench, report):
    data = json.load(open(bench))
    fam = {}
    for b in data["benchmarks"]:
        if b.get("run_type", "iteration") != "iteration":
            continue
        name, n = b["name"].split("/")[:2]
        fam.setdefault(name, []).append((int(n), b["cpu_time"], b.get("nu", math.nan)))
    out = {"context": data.get("context", {}), "families": {}}
    lines = ["| benchmark | " + " | ".join(f"n={n}" for n, _, _ in sorted(next(iter(fam.values())))) +
             " | p (all n) | p (n >= 8) |", "|---" * (len(next(iter(fam.values()))) + 3) + "|"]
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 5))
    for name, rows in sorted(fam.items()):
        rows.sort()
        ns = [r[0] for r in rows]
        ts = [r[1] for r in rows]
        p_all, _ = fit(ns, ts)
        big = [(n, t) for n, t in zip(ns, ts) if n >= 8]
        p_big, c_big = fit([n for n, _ in big], [t for _, t in big])
        out["families"][name] = {"n": ns, "cpu_us": ts, "nu": [r[2] for r in rows], "exponent_all": p_all,
                                 "exponent_n_ge_8": p_big}
        lines.append(f"| {name} | " + " | ".join(f"{t:.1f}" for t in ts) + f" | {p_all:.2f} | {p_big:.2f} |")
        ax.loglog(ns, ts, "o-", label=f"{name} (p = {p_big:.2f} for n >= 8)")
    ax.set_xlabel("elements n")
    ax.set_ylabel("CPU time [us]")
    ax.set_title("one evaluation (realize Acceleration) and one RK-Merson step", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(report, "bench_step.png"), dpi=110)
    json.dump(out, open(os.path.join(report, "bench_step_fit.json"), "w"), indent=1)
    open(os.path.join(report, "bench_step.md"), "w").write(
        "CPU time per call [us] (Google Benchmark, bench_step), and the fitted exponent p of cost ~ n^p\n\n" +
        "\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main(*sys.argv[1:3])
