#!/usr/bin/python3
"""Refinement study: the Simbody model against the reference formulation (issue 6).

Runs `compare_models` on the paper's scenes for a ladder of rod meshes with the
Simbody accuracy tightened and the reference's RK4 step reduced, plus experiments
that separate the causes of the difference at the paper's 6 elements, and writes

  OUT/reference_comparison.md   report (tables, reading, the command that remakes it)
  OUT/refinement.csv            one row per run: case, elements, settings, differences, CPU
  OUT/refinement.png            relative differences of tip v and gamma against the mesh
  OUT/comparison_6_elements.png overlay of the two runs at 6 elements (compare_models' plot)

usage: reference_comparison.py COMPARE_MODELS [--out validation/reports/reference_comparison]
                               [--work /tmp/reference_comparison] [--quick]
(--quick: short window and three meshes, for trying the script; not the report.
 --reuse: runs already in the work directory with the same arguments are not repeated.)
"""
import argparse
import csv
import json
import os
import shutil
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCENES = os.path.join(ROOT, "examples", "scenes")
QUANTITIES = ["tip_u_m", "tip_v_m", "tip_w_m", "tip_beta_rad", "tip_gamma_rad"]


REUSE = False


def run(exe, work, name, scene, elements, accuracy, step, duration, window, extra=()):
    out = os.path.join(work, name)
    cmd = [exe, os.path.join(SCENES, scene), "-o", out,
           "--set", f"mechanism.rod.elements={elements}",
           "--set", f"integrator.accuracy={accuracy}",
           "--set", f"run.duration={duration}",
           "--reference-step", repr(step),
           "--window", repr(window[0]), repr(window[1])] + list(extra)
    if name != "paper_6":
        cmd.append("--no-plot")
    cmdfile = os.path.join(out, "command.txt")
    if REUSE and os.path.exists(cmdfile) and open(cmdfile).read() == " ".join(cmd[1:]):
        print("reusing", out, flush=True)
    else:
        print("+", " ".join(cmd), flush=True)
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        with open(cmdfile, "w") as f:
            f.write(" ".join(cmd[1:]))
    with open(os.path.join(out, "record.json")) as f:
        rec = json.load(f)
    row = {"case": name.rsplit("_", 1)[0], "scene": scene, "elements": elements,
           "simbody_accuracy": accuracy, "reference_step_s": step,
           "reference_mass": rec["reference"]["parameters"]["rodMass"],
           "reference_rdot": rec["reference"]["parameters"]["keepRdot"],
           "split": f'{rec["reference"]["parameters"]["regionA_n"]}+{rec["reference"]["parameters"]["regionB_m"]}',
           "simbody_cpu_s": rec["simbody"]["cpu_time_s"], "simbody_steps": rec["simbody"]["integrator"]["steps_taken"],
           "reference_cpu_s": rec["reference"]["cpu_time_s"]}
    for d in rec["differences"]:
        if d["column"] in QUANTITIES + ["tip_v_pin_m"]:
            key = d["column"]
            row[f"{key}_peak_simbody"] = d["peak_simbody"]
            row[f"{key}_peak_reference"] = d["peak_reference"]
            row[f"{key}_max_abs"] = d["max_abs"]
            row[f"{key}_rms"] = d["rms"]
            row[f"{key}_rel_max"] = d["rel_max"] if d["rel_max"] is not None else ""
            row[f"{key}_rel_rms"] = d["rel_rms"] if d["rel_rms"] is not None else ""
    return row, out


def read_columns(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def axial_kinematics(paper_dir, nordot_dir, window):
    """Tip u at 6 elements: Simbody's paper-frame u split into its elastic part in its own
    rod frame F and the second-order frame-change term (v_F^2 - v^2) / (2 L)."""
    path = os.path.join(paper_dir, "simbody.csv")
    if not os.path.exists(path):
        return []
    c = read_columns(path)
    if "simbody_tip_u_F_m" not in c:
        return []
    L = 1.0
    sel = [i for i, t in enumerate(c["time_s"]) if window[0] - 1e-12 <= t <= window[1] + 1e-12]
    peak = lambda xs: max(abs(xs[i]) for i in sel)
    second = [(c["simbody_tip_v_F_m"][i] ** 2 - c["tip_v_m"][i] ** 2) / (2 * L) for i in range(len(c["time_s"]))]
    rest = [c["tip_u_m"][i] - c["simbody_tip_u_F_m"][i] - second[i] for i in range(len(second))]
    ref = read_columns(os.path.join(paper_dir, "reference.csv"))
    ref_nordot = read_columns(os.path.join(nordot_dir, "reference.csv")) if os.path.exists(
        os.path.join(nordot_dir, "reference.csv")) else None
    out = ["## 5. Tip u at 6 elements: exact against linearized kinematics\n\n",
           "Simbody's tip u in the paper frame is cos(delta)(L + u_F) - sin(delta) v_F - L, with u_F, v_F the tip "
           "in its own rod frame F (clamped to the root section at A) and delta the angle between the frames; to "
           "second order u = u_F + (v_F^2 - v^2) / (2 L), a pure frame-change term that the linear reference "
           "(Eq. (25): u is a nodal coordinate of the paper frame) does not have. Peaks over the window:\n\n",
           "| quantity | peak [m] |\n| --- | --- |\n",
           f"| Simbody tip u (paper frame) | {peak(c['tip_u_m']):.3g} |\n",
           f"| Simbody u_F (elastic axial displacement in F) | {peak(c['simbody_tip_u_F_m']):.3g} |\n",
           f"| (v_F^2 - v^2) / (2 L) (second-order frame change) | {peak(second):.3g} |\n",
           f"| remainder u - u_F - (v_F^2 - v^2)/(2L) (third order) | {peak(rest):.3g} |\n",
           f"| reference tip u, rdot_i kept (the paper's) | {peak(ref['tip_u_m']):.3g} |\n"]
    if ref_nordot:
        out.append(f"| reference tip u, rigid halves, rdot_i dropped | {peak(ref_nordot['tip_u_m']):.3g} |\n")
    return out + ["\n"]


def pct(v):
    return "-" if v in ("", None) else f"{100 * float(v):.3g} %"


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("compare_models")
    ap.add_argument("--out", default=os.path.join(ROOT, "validation", "reports", "reference_comparison"))
    ap.add_argument("--work", default="/tmp/reference_comparison")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--reuse", action="store_true",
                    help="reuse runs in the work directory made with the same arguments (to remake the report)")
    a = ap.parse_args(argv)
    global REUSE
    REUSE = a.reuse
    os.makedirs(a.out, exist_ok=True)
    os.makedirs(a.work, exist_ok=True)
    duration, window = (0.02, (0.005, 0.02)) if a.quick else (0.2, (0.05, 0.2))
    meshes = [2, 4, 8] if a.quick else [2, 4, 6, 8, 12, 16]
    acc, step = 1e-7, 4e-6   # Simbody accuracy, reference RK4 step of the ladder
    rows = []
    exe = a.compare_models
    # 1. The paper's formulation (consistent mass, rdot_i kept) against the Simbody model.
    for n in meshes:
        rows.append(run(exe, a.work, f"paper_{n}", "paper_uncoupled.toml", n, acc, step, duration, window)[0])
    # 2. The reference with the Simbody rod's node inertia (rigid half elements).
    for n in meshes:
        rows.append(run(exe, a.work, f"rigidhalf_{n}", "paper_uncoupled.toml", n, acc, step, duration, window,
                        ["--reference-mass", "rigid-half-elements"])[0])
    # 3. ... and without the paper's rdot_i (mesh velocity taken as material velocity).
    for n in meshes:
        rows.append(run(exe, a.work, f"rigidhalf-nordot_{n}", "paper_uncoupled.toml", n, acc, step, duration, window,
                        ["--reference-mass", "rigid-half-elements", "--reference-no-rdot"])[0])
    if not a.quick:
        # 4. Time integration: both tightened at 6 elements.
        rows.append(run(exe, a.work, "tight-time_6", "paper_uncoupled.toml", 6, 1e-9, 1e-6, duration, window)[0])
        rows.append(run(exe, a.work, "loose-time_6", "paper_uncoupled.toml", 6, 1e-6, 4e-6, duration, window)[0])
        # 5. The coupled scene at the paper's 6 elements.
        rows.append(run(exe, a.work, "coupled_6", "paper_coupled.toml", 6, acc, step, duration, window)[0])
        rows.append(run(exe, a.work, "coupled-rigidhalf_6", "paper_coupled.toml", 6, acc, step, duration, window,
                        ["--reference-mass", "rigid-half-elements"])[0])

    keys = list(rows[0].keys())
    for r in rows:
        for k in r:
            if k not in keys:
                keys.append(k)
    with open(os.path.join(a.out, "refinement.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    six = os.path.join(a.work, "paper_6", "comparison.png")
    if os.path.exists(six):
        shutil.copy(six, os.path.join(a.out, "comparison_6_elements.png"))

    # Plot: relative max difference of v and gamma against the mesh, per case.
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, q in zip(axes, ["tip_v_m", "tip_gamma_rad"]):
        for case, label in [("paper", "paper's formulation (consistent, rdot kept)"),
                            ("rigidhalf", "reference with rigid-half-element mass"),
                            ("rigidhalf-nordot", "... and rdot dropped")]:
            sel = [r for r in rows if r["case"] == case]
            ax.loglog([r["elements"] for r in sel], [100 * float(r[f"{q}_rel_max"]) for r in sel], "o-", label=label)
        ax.set_xlabel("rod elements")
        ax.set_ylabel(f"max |d| / peak [%]")
        ax.set_title(q, fontsize=10)
        ax.set_xticks(meshes)
        ax.set_xticklabels([str(n) for n in meshes])
        ax.minorticks_off()
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"uncoupled scene, t = {window[0]} .. {window[1]} s")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "refinement.png"), dpi=110)

    # Report.
    def table(case, cols):
        sel = [r for r in rows if r["case"] == case]
        head = "| elements | split | " + " | ".join(c[1] for c in cols) + " | CPU Simbody [s] | CPU reference [s] |\n"
        head += "|" + " --- |" * (len(cols) + 4) + "\n"
        for r in sel:
            head += f"| {r['elements']} | {r['split']} | " + " | ".join(c[2](r) for c in cols) + \
                    f" | {float(r['simbody_cpu_s']):.3g} | {float(r['reference_cpu_s']):.3g} |\n"
        return head

    rel = lambda q: (lambda r: pct(r[f"{q}_rel_max"]) + " / " + pct(r[f"{q}_rel_rms"]))
    # Peaks: Simbody and reference, and their relative difference (amplitude, free of the
    # phase drift that dominates max abs(d) over a long window).
    peaks = lambda q: (lambda r: f"{float(r[q + '_peak_simbody']):.4g} / {float(r[q + '_peak_reference']):.4g} "
                                 f"({100 * (float(r[q + '_peak_simbody']) / float(r[q + '_peak_reference']) - 1):+.2f} %)")
    cols = [("tip_v_m", "tip v max / RMS of d", rel("tip_v_m")),
            ("tip_v_m", "peak tip v [m] Simbody / reference", peaks("tip_v_m")),
            ("tip_gamma_rad", "tip gamma max / RMS of d", rel("tip_gamma_rad")),
            ("tip_u_m", "tip u max / RMS of d", rel("tip_u_m")),
            ("tip_u_m", "peak tip u [m] Simbody / reference", peaks("tip_u_m"))]
    cmd = "build/validation/compare/compare_models"
    lines = [f"# Simbody model against the reference formulation: refinement study\n\n",
             "Generated by `validation/compare/reference_comparison.py` (do not edit by hand); remake with\n\n",
             f"    nice /usr/bin/python3 validation/compare/reference_comparison.py {cmd}\n\n",
             f"Scene `examples/scenes/paper_uncoupled.toml` (and `paper_coupled.toml` in section 4), "
             f"{duration} s from the undeformed state; differences d = Simbody - reference over "
             f"t = {window[0]} .. {window[1]} s, relative to the larger peak of the two runs in that window "
             f"(max abs(d) / peak and RMS(d) / peak). Simbody: RK-Merson, accuracy {acc}, the rod's default node "
             f"mass (rigid half elements); reference: RK4, h = {step} s, rod split by length at the joint. "
             "Per-run CSVs, records and summaries: `compare_models` in the work directory; every row: `refinement.csv`.\n\n",
             "## 1. The paper's formulation against the Simbody model\n\n",
             table("paper", cols),
             "\n## 2. Reference with the Simbody rod's mass representation (rigid half elements)\n\n",
             table("rigidhalf", cols),
             "\n## 3. ... and without the paper's rdot_i term (mesh velocity counted as material velocity)\n\n",
             table("rigidhalf-nordot", cols), "\n"]
    if not a.quick:
        lines += ["## 4. Time integration and the coupled scene at 6 elements\n\n",
                  "| case | scene | Simbody accuracy | reference h [s] | tip v max / RMS | tip gamma max / RMS | "
                  "tip u max / RMS | tip w max / RMS | CPU Simbody [s] | CPU reference [s] |\n",
                  "|" + " --- |" * 10 + "\n"]
        for r in rows:
            if r["elements"] == 6:
                lines.append(f"| {r['case']} | {r['scene']} | {r['simbody_accuracy']} | {r['reference_step_s']} | "
                             f"{rel('tip_v_m')(r)} | {rel('tip_gamma_rad')(r)} | {rel('tip_u_m')(r)} | "
                             f"{rel('tip_w_m')(r)} | {float(r['simbody_cpu_s']):.3g} | "
                             f"{float(r['reference_cpu_s']):.3g} |\n")
        lines.append("\n")
    lines += axial_kinematics(os.path.join(a.work, "paper_6"), os.path.join(a.work, "rigidhalf-nordot_6"), window)
    lines.append("![refinement](refinement.png)\n\n![6 elements](comparison_6_elements.png)\n\n")
    notes = os.path.join(HERE, "reference_comparison_reading.md")
    if os.path.exists(notes):
        with open(notes) as f:
            lines.append("\n" + f.read())
    with open(os.path.join(a.out, "reference_comparison.md"), "w") as f:
        f.write("".join(lines))
    print("wrote", os.path.join(a.out, "reference_comparison.md"))


if __name__ == "__main__":
    main(sys.argv[1:])
