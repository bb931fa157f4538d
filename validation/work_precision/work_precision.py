#!/usr/bin/python3
"""Work-precision study (issue 8): error in tip v against CPU time for Simbody's
integrators, rod element counts and node coordinate choices, and for the
hand-rolled RK4 of the paper's own formulation (validation/reference).

Every Simbody point is one `flexmech run` of a paper scene with `--set`
overrides over a short window (WINDOW, default 0.02 s: a third of a crank
revolution at 100 rad/s; the full 0.2 s costs 10x more), output every 1e-4 s.

Error. e = max_t |v(t) - v_ref(t)| / max_t |v_ref(t)| over the window's output
rows (v = tip_v_m, the paper's rod frame), against two references, both stated
in the report:
  - e_total: the converged reference, a refined mesh (REF_ELEMENTS rod
    elements) at a tight tolerance (rk-merson, accuracy REF_ACCURACY): mesh plus
    time-integration error;
  - e_time: the same mesh at the tight tolerance: the integrator's own error.
The hand-rolled RK4 (reference_run) solves a different discretisation (the
paper's, rod regions 4 + 2), so its error is e_time against its own h = 1e-6 s
run; the Simbody points use the same measure when compared with it.

CPU time is the run's thread CPU (record.json cpu_time_s; reference_run.json
cpu time), on a 2-core machine shared with other builds (indicative to ~20 %).

usage: work_precision.py FLEXMECH REFERENCE_RUN SCENE_DIR WORKDIR REPORTDIR [--window s] [--quick]
"""
import csv
import json
import math
import os
import subprocess
import sys

WINDOW = 0.02
REF_ELEMENTS = {"uncoupled": 24, "coupled": 12}
REF_ACCURACY = 1e-9
CPU_LIMIT = 20.0       # per study point [s]; a point over it is reported failed
REF_CPU_LIMIT = 900.0  # per reference run

SIMBODY_TYPES = [  # (label, overrides)
    ("rk-merson", ['integrator.type="rk-merson"']),
    ("rk-feldberg", ['integrator.type="rk-feldberg"']),
    ("rk3", ['integrator.type="rk3"']),
    ("cpodes-1", ['integrator.type="cpodes"', "integrator.order_limit=1"]),
    ("cpodes-2", ['integrator.type="cpodes"', "integrator.order_limit=2"]),
    ("cpodes-5", ['integrator.type="cpodes"', "integrator.order_limit=5"]),
    ("verlet", ['integrator.type="verlet"']),
    ("semi-explicit-euler2", ['integrator.type="semi-explicit-euler2"']),
]
ACCURACIES = [1e-2, 1e-3, 1e-4, 1e-6, 1e-8]
LOW_ORDER = ("cpodes-1", "verlet", "semi-explicit-euler2")  # not asked for 1e-8 (10^4+ steps per ms)
FIXED = [  # (label, type, steps)
    ("rk4-fixed (runner)", "rk4-fixed", [2e-5, 1e-5, 5e-6]),
    ("rk-merson fixed step", "rk-merson", [2e-5, 1e-5]),
    # implicit (issue 14): the step is set by accuracy, not by omega_max; full 0.2 s rows
    # in alpha_study.py (generalized_alpha.md)
    ("generalized-alpha", "generalized-alpha", [1e-4, 5e-5, 2.5e-5]),
]
REFERENCE_STEPS = {"uncoupled": [2e-5, 1e-5, 5e-6, 2.5e-6], "coupled": [7e-6, 5e-6, 4e-6, 2.5e-6]}


def run_flexmech(flexmech, scene, out, overrides, window, cpu_limit=None):
    os.makedirs(out, exist_ok=True)
    rec = os.path.join(out, "record.json")
    key = json.dumps([scene, overrides, window])
    cache = os.path.join(out, "key.json")
    if os.path.exists(cache) and os.path.exists(rec) and open(cache).read() == key:
        pass  # already measured (re-running the report without re-running the study)
    else:
        cmd = [flexmech, "run", scene, "-o", out, "--set", f"run.duration={window}",
               "--set", f"run.cpu_limit={cpu_limit or CPU_LIMIT}"]
        for o in overrides:
            cmd += ["--set", o]
        p = subprocess.run(cmd, capture_output=True, text=True)
        open(cache, "w").write(key)
        open(os.path.join(out, "stderr.txt"), "w").write(p.stderr)
    if not os.path.exists(rec):  # bad input (exit 2): nothing run, the message is on stderr
        msg = open(os.path.join(out, "stderr.txt")).read().strip() if os.path.exists(os.path.join(out, "stderr.txt")) else ""
        return {"t": [], "v": [], "cpu": math.nan, "status": "bad input", "failure": msg, "steps": 0, "attempted": 0,
                "realizations": 0, "end": 0}
    r = json.load(open(rec))
    t, v = [], []
    with open(os.path.join(out, "run.csv")) as f:
        rd = csv.DictReader(f)
        for row in rd:
            t.append(float(row["time_s"]))
            v.append(float(row["tip_v_m"]))
    return {"t": t, "v": v, "cpu": r["cpu_time_s"], "status": r["status"], "failure": r.get("failure", ""),
            "steps": r["integrator"]["steps_taken"], "attempted": r["integrator"]["steps_attempted"],
            "realizations": r["integrator"]["realizations"], "end": r.get("end_time_s", 0)}


def run_reference(reference_run, scene, out, step, window):
    os.makedirs(out, exist_ok=True)
    key = json.dumps([scene, step, window])
    cache = os.path.join(out, "key.json")
    if not (os.path.exists(cache) and open(cache).read() == key):
        every = max(1, round(1e-4 / step))
        subprocess.run([reference_run, "--scene", scene, "--duration", str(window), "--step", str(step),
                        "--every", str(every), "--out", out], capture_output=True, text=True, check=True)
        open(cache, "w").write(key)
    j = json.load(open(os.path.join(out, "reference_run.json")))
    cpu = find_cpu(j, scene)
    t, v = [], []
    with open(os.path.join(out, f"reference_{scene}.csv")) as f:
        for row in csv.DictReader(f):
            t.append(float(row["time"]))
            v.append(float(row["tip_v"]))
    return {"t": t, "v": v, "cpu": cpu, "status": "completed", "steps": round(window / step), "failure": ""}


def find_cpu(j, scene):
    """reference_run.json: 'cpu_seconds' of the scene's run (wherever the record nests it)."""
    if isinstance(j, dict):
        if "cpu_seconds" in j and j.get("scene", scene) == scene:
            return j["cpu_seconds"]
        items = j.values()
    elif isinstance(j, list):
        items = j
    else:
        return None
    for x in items:
        c = find_cpu(x, scene)
        if c is not None:
            return c
    return None


def interp(t, tr, vr):
    out, j = [], 0
    for x in t:
        while j + 1 < len(tr) - 1 and tr[j + 1] < x:
            j += 1
        if j + 1 >= len(tr):
            out.append(vr[-1])
            continue
        a = (x - tr[j]) / (tr[j + 1] - tr[j]) if tr[j + 1] > tr[j] else 0.0
        out.append(vr[j] + a * (vr[j + 1] - vr[j]))
    return out


def rel_error(run, ref, window):
    if run["status"] != "completed" or not run["t"]:
        return math.nan
    if any(not math.isfinite(x) for x in run["v"]):
        return math.nan
    vr = interp(run["t"], ref["t"], ref["v"])
    peak = max(abs(x) for x in ref["v"])
    return max(abs(a - b) for a, b in zip(run["v"], vr)) / peak


def pareto(points):
    """Indices of the non-dominated points in (cpu, error): no other point is both cheaper and more accurate."""
    idx = [i for i, p in enumerate(points) if math.isfinite(p["e"]) and p["e"] > 0]
    front = []
    for i in sorted(idx, key=lambda i: points[i]["cpu"]):
        if not front or points[i]["e"] < points[front[-1]]["e"]:
            front.append(i)
    return front


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    window = WINDOW
    if "--window" in argv:
        window = float(argv[argv.index("--window") + 1])
        args.remove(argv[argv.index("--window") + 1])
    quick = "--quick" in argv
    flexmech, reference_run, scene_dir, work, report = args[:5]
    os.makedirs(report, exist_ok=True)
    scenes = {s: os.path.join(scene_dir, f"paper_{s}.toml") for s in ("uncoupled", "coupled")}
    points = []

    def simbody(scene, label, group, overrides, elements=6, acc=None, fixed=None, coords="paper5/rod5"):
        name = f"{scene}_" + "_".join(o.replace('"', "").replace("=", "-").replace(".", "").replace("[", "").replace("]", "")
                                      for o in overrides)
        tag = name if len(name) < 120 else name[:100] + str(abs(hash(name)) % 10**8)
        r = run_flexmech(flexmech, scenes[scene], os.path.join(work, tag), overrides, window,
                         REF_CPU_LIMIT if group == "reference" else CPU_LIMIT)
        p = {"scene": scene, "group": group, "label": label, "elements": elements, "accuracy": acc, "fixed_step": fixed,
             "coordinates": coords, "cpu": r["cpu"], "steps": r["steps"], "status": r["status"],
             "failure": r["failure"][:200], "run": r, "mean_step": (r["end"] / r["steps"]) if r["steps"] else math.nan}
        points.append(p)
        print(f"{scene:9s} {group:12s} {label:24s} n={elements:2d} acc={acc} h={fixed} {coords}: cpu {r['cpu']:.3g} s, "
              f"{r['steps']} steps, {r['status']} {r['failure'][:150]}", flush=True)
        return p

    # 1. converged references (refined mesh, tight tolerance), and same-mesh tight runs
    refs = {}
    for scene in scenes:
        ne = REF_ELEMENTS[scene]
        refs[(scene, "converged")] = simbody(scene, "reference", "reference",
                                             [f"mechanism.rod.elements={ne}", f"integrator.accuracy={REF_ACCURACY}"],
                                             elements=ne, acc=REF_ACCURACY)
    elements_u = [2, 4, 6, 8, 16] if not quick else [2, 6]
    for n in elements_u:
        refs[("uncoupled", n)] = simbody("uncoupled", "reference", "reference",
                                         [f"mechanism.rod.elements={n}", f"integrator.accuracy={REF_ACCURACY}"],
                                         elements=n, acc=REF_ACCURACY)
    refs[("coupled", 6)] = simbody("coupled", "reference", "reference", [f"integrator.accuracy={REF_ACCURACY}"],
                                   elements=6, acc=REF_ACCURACY)
    refs[("uncoupled", "rod6-torsion")] = simbody("uncoupled", "reference", "reference",
                                                  ["mechanism.rod.torsion=true", f"integrator.accuracy={REF_ACCURACY}"],
                                                  coords="paper5/rod6", acc=REF_ACCURACY)

    # 2. uncoupled broad sweep: every integrator over the accuracies, 6 elements
    accs = ACCURACIES if not quick else [1e-3, 1e-6]
    for label, ov in SIMBODY_TYPES:
        for a in accs:
            if label in LOW_ORDER and a < 1e-6:
                continue
            simbody("uncoupled", label, "integrators", ov + [f"integrator.accuracy={a}"], acc=a)
    for label, typ, steps in FIXED:
        for h in steps:
            simbody("uncoupled", label, "integrators", [f'integrator.type="{typ}"', f"integrator.fixed_step={h}"], fixed=h)
    # element counts for the leading integrators
    for n in elements_u:
        if n == 6:
            continue
        for label, ov in [SIMBODY_TYPES[0], SIMBODY_TYPES[2], SIMBODY_TYPES[4]]:
            for a in [1e-3, 1e-6]:
                simbody("uncoupled", label, "elements", ov + [f"integrator.accuracy={a}", f"mechanism.rod.elements={n}"],
                        elements=n, acc=a)
    # coordinate choice of the rod: torsion carried (Bushing, 6 per node)
    for a in [1e-3, 1e-6]:
        simbody("uncoupled", "rk-merson", "coordinates", ['integrator.type="rk-merson"', f"integrator.accuracy={a}",
                                                          "mechanism.rod.torsion=true"], acc=a, coords="paper5/rod6")

    # 3. coupled key points
    key = [("rk-merson", SIMBODY_TYPES[0][1], [1e-3, 1e-4, 1e-6, 1e-8]),
           ("rk-feldberg", SIMBODY_TYPES[1][1], [1e-4]),
           ("rk3", SIMBODY_TYPES[2][1], [1e-3, 1e-6]),
           ("cpodes-2", SIMBODY_TYPES[4][1], [1e-3, 1e-6]),
           ("verlet", SIMBODY_TYPES[6][1], [1e-3])]
    if quick:
        key = key[:1]
    for label, ov, al in key:
        for a in al:
            simbody("coupled", label, "integrators", ov + [f"integrator.accuracy={a}"], acc=a)
    for h in ([1e-5, 5e-6] if not quick else [1e-5]):
        simbody("coupled", "rk4-fixed (runner)", "integrators", ['integrator.type="rk4-fixed"', f"integrator.fixed_step={h}"],
                fixed=h)
    for h in ([2e-4, 1e-4, 5e-5] if not quick else [1e-4]):
        simbody("coupled", "generalized-alpha", "integrators",
                ['integrator.type="generalized-alpha"', f"integrator.fixed_step={h}", f"run.output_interval={max(h, 1e-4)}"],
                fixed=h)
    for coords in (["full6", "torsion"] if not quick else []):
        simbody("coupled", "rk-merson", "coordinates",
                ['integrator.type="rk-merson"', "integrator.accuracy=1e-4", f"shafts[0].coordinates=\"{coords}\"",
                 f"shafts[1].coordinates=\"{coords}\""], acc=1e-4, coords=f"{coords}/rod5")

    # 4. the hand-rolled RK4 of the paper's formulation
    rk4refs = {}
    for scene in scenes:
        rk4refs[scene] = run_reference(reference_run, scene, os.path.join(work, f"ref_{scene}_h1e-6"), 1e-6, window)
        rk4refs[scene]["cpu_ref"] = rk4refs[scene]["cpu"]
        for h in (REFERENCE_STEPS[scene] if not quick else REFERENCE_STEPS[scene][:1]):
            r = run_reference(reference_run, scene, os.path.join(work, f"ref_{scene}_h{h:g}"), h, window)
            p = {"scene": scene, "group": "hand-rolled", "label": "hand-rolled RK4 (reference_run)", "elements": 6,
                 "accuracy": None, "fixed_step": h, "coordinates": "paper (regions 4+2)", "cpu": r["cpu"],
                 "steps": r["steps"], "status": "completed", "failure": "", "run": r, "mean_step": h}
            points.append(p)
            print(f"{scene:9s} hand-rolled RK4 h={h:g}: cpu {r['cpu']:.3g} s", flush=True)

    # errors
    for p in points:
        if p["group"] == "reference":
            p["e"], p["e_time"] = math.nan, math.nan
            continue
        if p["group"] == "hand-rolled":
            p["e"] = math.nan
            p["e_time"] = rel_error(p["run"], rk4refs[p["scene"]], window)
            continue
        p["e"] = rel_error(p["run"], refs[(p["scene"], "converged")]["run"], window)
        same = refs.get((p["scene"], p["elements"])) if p["coordinates"] in ("paper5/rod5",) else None
        if p["coordinates"] == "paper5/rod6":
            same = refs[("uncoupled", "rod6-torsion")]
        p["e_time"] = rel_error(p["run"], same["run"], window) if same else math.nan
    # mesh error of the same-mesh references themselves
    mesh_err = {}
    for (scene, n), r in refs.items():
        if isinstance(n, int):
            mesh_err[(scene, n)] = rel_error(r["run"], refs[(scene, "converged")]["run"], window)

    write_outputs(points, refs, rk4refs, mesh_err, window, report)
    return 0


def fmt(x, f=".3g"):
    return "-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else format(x, f)


def write_outputs(points, refs, rk4refs, mesh_err, window, report):
    cols = ["scene", "group", "label", "elements", "coordinates", "accuracy", "fixed_step", "status", "cpu", "steps",
            "mean_step", "e", "e_time", "failure"]
    with open(os.path.join(report, "work_precision.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["scene", "group", "integrator", "rod_elements", "coordinates", "accuracy", "fixed_step_s", "status",
                    "cpu_s", "steps", "mean_step_s", "error_total_rel", "error_time_rel", "failure"])
        for p in points:
            w.writerow([p[c] if not isinstance(p[c], float) else f"{p[c]:.6g}" for c in cols])
    meta = {"window_s": window, "reference_elements": REF_ELEMENTS, "reference_accuracy": REF_ACCURACY,
            "reference_integrator": "rk-merson", "cpu_limit_s": CPU_LIMIT,
            "error": "max_t |v - v_ref| / max_t |v_ref| over the window's 1e-4 s rows, v = tip_v_m (paper rod frame)",
            "reference_cpu_s": {f"{k[0]}:{k[1]}": r["cpu"] for k, r in refs.items()},
            "hand_rolled_reference_step_s": 1e-6,
            "mesh_error_of_same_mesh_references": {f"{k[0]}:{k[1]}": v for k, v in mesh_err.items()}}
    # Two fronts per scene: on e_total (mesh + time: decides the element count) and on
    # e_time (the integrator's own error on the paper's 6-element rod, incl. the hand-rolled
    # RK4: decides the integrator).
    for scene in ("uncoupled", "coupled"):
        for key, groups, mark in (("e", ("integrators", "elements", "coordinates"), "pareto"),
                                  ("e_time", ("integrators", "elements", "coordinates", "hand-rolled"), "pareto_time")):
            # the integrator front compares integrators on one problem: the paper's 6 rod elements
            pts = [p for p in points if p["scene"] == scene and p["group"] in groups and (key == "e" or p["elements"] == 6)]
            fr = [pts[i] for i in pareto([{"cpu": p["cpu"], "e": p[key]} for p in pts])]
            for p in fr:
                p[mark] = True
            meta[f"{mark}_front_{scene}"] = [{k: p[k] for k in ("label", "elements", "coordinates", "accuracy",
                                                                 "fixed_step", "cpu", "e", "e_time")} for p in fr]
    json.dump(meta, open(os.path.join(report, "work_precision.json"), "w"), indent=1, default=str)
    plot(points, report)
    md = ["# Work-precision: tip v error against CPU time (generated by work_precision.py)", "",
          f"Window {window} s from the paper's initial state, output every 1e-4 s. "
          f"Converged reference: rod {REF_ELEMENTS['uncoupled']} elements (uncoupled) / {REF_ELEMENTS['coupled']} "
          f"(coupled), rk-merson at accuracy {REF_ACCURACY:g}. Error = max |v - v_ref| / max |v_ref| over the "
          "window; `e_total` against the converged reference (mesh + time), `e_time` against the same mesh at the "
          "tight tolerance (integrator only). Hand-rolled RK4: `e_time` against its own h = 1e-6 s run.", "",
          "| scene | group | integrator | rod el. | coords | accuracy | fixed h [s] | status | CPU [s] | steps | mean h [s] | e_total | e_time | Pareto front (on) |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for p in points:
        if p["group"] == "reference":
            continue
        md.append(f"| {p['scene']} | {p['group']} | {p['label']} | {p['elements']} | {p['coordinates']} | "
                  f"{fmt(p['accuracy'], 'g')} | {fmt(p['fixed_step'], 'g')} | {p['status']} | {fmt(p['cpu'])} | "
                  f"{p['steps']} | {fmt(p['mean_step'])} | {fmt(p['e'])} | {fmt(p['e_time'])} | "
                  f"{' '.join(k for k, m in (('total', 'pareto'), ('time', 'pareto_time')) if p.get(m))} |")
    md += ["", "Mesh error of the same-mesh references (against the converged reference):", ""]
    md += [f"- {k[0]}, {k[1]} elements: {fmt(v)}" for k, v in mesh_err.items()]
    md += ["", "Reference CPU: " + ", ".join(f"{k[0]} {k[1]}: {r['cpu']:.3g} s" for k, r in refs.items())]
    open(os.path.join(report, "table.md"), "w").write("\n".join(md) + "\n")


def plot(points, report):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    for scene in ("uncoupled", "coupled"):
        fig, axes = plt.subplots(1, 2, figsize=(13, 5.5))
        for ax, key, title in ((axes[0], "e", "error vs converged reference (mesh + time)"),
                               (axes[1], "e_time", "integrator error (same mesh, tight tolerance)")):
            labels = sorted({p["label"] for p in points if p["scene"] == scene and p["group"] != "reference"})
            for lab in labels:
                for group, marker in (("integrators", "o-"), ("hand-rolled", "s--"), ("coordinates", "^"),
                                      ("elements", "x")):
                    ps = sorted([p for p in points if p["scene"] == scene and p["label"] == lab and p["group"] == group
                                 and math.isfinite(p[key]) and p[key] > 0], key=lambda p: p["cpu"])
                    if not ps:
                        continue
                    name = lab if group in ("integrators", "hand-rolled") else f"{lab} ({group})"
                    ax.loglog([p["cpu"] for p in ps], [p[key] for p in ps], marker, label=name, ms=5,
                              lw=1 if group in ("integrators", "hand-rolled") else 0)
            mark = "pareto" if key == "e" else "pareto_time"
            fr = [p for p in points if p["scene"] == scene and p.get(mark) and math.isfinite(p[key])]
            if fr:
                fr.sort(key=lambda p: p["cpu"])
                ax.loglog([p["cpu"] for p in fr], [p[key] for p in fr], "k-", lw=2.5, alpha=0.35, label="Pareto front")
            ax.axhline(1e-3, color="grey", ls=":", lw=1)
            ax.set_xlabel("CPU time [s]")
            ax.set_ylabel("max |v - v_ref| / max |v_ref|")
            ax.set_title(f"{scene}: {title}", fontsize=10)
            ax.grid(True, which="both", alpha=0.3)
        axes[1].legend(fontsize=7, loc="best")
        fig.tight_layout()
        fig.savefig(os.path.join(report, f"work_precision_{scene}.png"), dpi=110)
        plt.close(fig)
    # element counts: total error vs CPU, per element count (uncoupled)
    fig, ax = plt.subplots(figsize=(7, 5))
    for n in sorted({p["elements"] for p in points if p["scene"] == "uncoupled" and p["group"] in ("elements", "integrators")}):
        ps = sorted([p for p in points if p["scene"] == "uncoupled" and p["elements"] == n and p["accuracy"]
                     and p["group"] in ("elements", "integrators") and p["label"] in ("rk-merson", "rk3", "cpodes-2")
                     and math.isfinite(p["e"])], key=lambda p: p["cpu"])
        if ps:
            ax.loglog([p["cpu"] for p in ps], [p["e"] for p in ps], "o", label=f"{n} rod elements")
    ax.set_xlabel("CPU time [s]")
    ax.set_ylabel("error vs converged reference")
    ax.set_title("uncoupled: rod elements (rk-merson, rk3, cpodes-2)", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(report, "work_precision_elements.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
