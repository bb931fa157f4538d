#!/usr/bin/python3
"""Tutorial chapter 1 figures from tutorial_shaft_modes' frequencies.csv.

  plot_shaft_modes.py FREQUENCIES.csv FIGURE_DIR

writes FIGURE_DIR/shaft_theories.png (Timoshenko / Euler-Bernoulli frequency ratio
against mode number, both lengths) and FIGURE_DIR/shaft_convergence.png (finite
element error against the closed form, against the number of elements).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(open(argv[1]))]
    os.makedirs(argv[2], exist_ok=True)
    lengths = sorted({r["length_m"] for r in rows})

    fig, ax = plt.subplots(figsize=(5.5, 3.6))
    for L, marker in zip(lengths, "os"):
        sel = [r for r in rows if r["length_m"] == L and r["elements"] == 16]
        n = [r["mode"] for r in sel]
        ax.plot(n, [r["timoshenko_hz"] / r["euler_bernoulli_hz"] for r in sel], "-", marker=marker,
                mfc="none", label=f"Timoshenko, L = {L:g} m (L/D = {L / 0.037:.1f})")
        ax.plot(n, [r["rayleigh_hz"] / r["euler_bernoulli_hz"] for r in sel], ":", marker=marker, mfc="none",
                color="gray", label="rotary inertia only (Rayleigh)" if L == lengths[0] else None)
        ax.plot(n, [r["fe_timoshenko_hz"] / r["euler_bernoulli_hz"] for r in sel], "x", color="k",
                label="16 Timoshenko elements" if L == lengths[0] else None)
    ax.set_xlabel("mode n")
    ax.set_ylabel("f / f Euler-Bernoulli")
    ax.set_xticks([1, 2, 3, 4])
    ax.set_title("Simply supported steel shaft, r = 18.5 mm", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(argv[2], "shaft_theories.png"), dpi=110)

    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    L = lengths[0]
    for mode, color in ((1, "C0"), (3, "C3")):
        sel = [r for r in rows if r["length_m"] == L and r["mode"] == mode and r["elements"] >= 2]
        ne = [r["elements"] for r in sel]
        ax.loglog(ne, [abs(r["fe_timoshenko_hz"] / r["timoshenko_hz"] - 1) for r in sel], "o-", color=color,
                  label=f"Timoshenko, mode {mode}")
        ax.loglog(ne, [abs(r["fe_rayleigh_hz"] / r["rayleigh_hz"] - 1) for r in sel], "s--", color=color,
                  mfc="none", label=f"Rayleigh (no shear), mode {mode}")
    ax.loglog([4, 32], [3e-3, 3e-3 * (4 / 32) ** 2], "k-", lw=0.8, label="slope -2")
    ax.loglog([4, 32], [3e-5, 3e-5 * (4 / 32) ** 4], "k:", lw=0.8, label="slope -4")
    ax.set_xlabel("elements")
    ax.set_ylabel("|f FE / f closed form - 1|")
    ax.set_title(f"Element convergence, L = {L:g} m", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(argv[2], "shaft_convergence.png"), dpi=110)


if __name__ == "__main__":
    main(sys.argv)
