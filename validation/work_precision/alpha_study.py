#!/usr/bin/python3
"""The implicit generalized-alpha stepper (issue 14) over the full 0.2 s of the
paper's scenes, next to the explicit integrators: tip v error against the same
mesh's converged solution, CPU time, steps, realizations, Newton iterations and
Jacobian evaluations.

Scenes: paper_uncoupled.toml, paper_coupled.toml (node model, 6 rod elements) and
their modal variants paper_*_modal.toml. Reference for each: the same scene at
rk-merson accuracy REF_ACCURACY (e_time of work_precision.py: the integrator's own
error; the mesh error is the modal-bodies issue's business). The rows of the
explicit integrators for comparison are the cheapest ones of goal.md/goal_modal.md
(rk4-fixed just inside its stability limit) run again here on the same machine.

e = max_t |v(t) - v_ref(t)| / max_t |v_ref(t)| over the 1e-4 s rows (2e-4 s for the
modal scenes, their own output interval), v = tip_v_m.

--refine N (node scenes only): every element of the rod and of both shafts split into N
equal ones (the goal's "4x refined mesh" is --refine 4: rod 24 elements, shafts 16 and 20);
the reference is then the refined mesh's own converged solution.

usage: alpha_study.py FLEXMECH SCENE_DIR WORKDIR REPORTDIR [--scenes a,b] [--steps h1,h2] [--rho r] [--refine N]
       [--repeats K] (default 3: each run's CPU the least of K)
"""
import json
import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import work_precision as wp  # noqa: E402

DURATION = 0.2
REF_ACCURACY = 1e-9
TARGET = 1e-3
STEPS = [2e-4, 1e-4, 5e-5, 2.5e-5]
SCENES = ["coupled", "uncoupled", "coupled_modal", "uncoupled_modal"]
EXTRA_STEPS = {"coupled": [2e-4], "uncoupled": [5e-5], "coupled_modal": [2e-4], "uncoupled_modal": [5e-5]}
EXPLICIT = {  # (label, overrides): the explicit runs to stand beside
    "coupled": [("rk4-fixed 1e-5", ['integrator.type="rk4-fixed"', "integrator.fixed_step=1e-5"])],
    "uncoupled": [("rk4-fixed 2e-5", ['integrator.type="rk4-fixed"', "integrator.fixed_step=2e-5"])],
    "coupled_modal": [("rk-merson 1e-3", ["integrator.accuracy=1e-3"])],
    "uncoupled_modal": [("rk-merson 1e-3", ["integrator.accuracy=1e-3"])],
}


# The node scenes' stations (examples/scenes/paper_coupled.toml, paper_uncoupled.toml)
# and rod elements, for --refine.
SHAFT_STATIONS = [[0.0, 0.0635, 0.127, 0.1905, 0.254], [0.0, 0.0635, 0.127, 0.1905, 0.254, 0.284]]
ROD_ELEMENTS = 6


def refined(n):
    """Overrides that split every rod and shaft element into n."""
    def split(st):
        out = [a + (b - a) * k / n for a, b in zip(st[:-1], st[1:]) for k in range(n)] + [st[-1]]
        return "[" + ",".join(f"{x:.10g}" for x in out) + "]"
    return [f"mechanism.rod.elements={ROD_ELEMENTS * n}"] + \
        [f"shafts[{i}].stations={split(st)}" for i, st in enumerate(SHAFT_STATIONS)]


def record(out):
    try:
        return json.load(open(os.path.join(out, "record.json")))["integrator"]
    except (OSError, KeyError, ValueError):
        return {}


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    opts = {argv[i][2:]: argv[i + 1] for i in range(1, len(argv) - 1) if argv[i].startswith("--")}
    for v in opts.values():
        args.remove(v)
    flexmech, scene_dir, work, report = args[:4]
    scenes = opts["scenes"].split(",") if "scenes" in opts else SCENES
    steps = [float(x) for x in opts["steps"].split(",")] if "steps" in opts else STEPS
    rho = float(opts.get("rho", 0.9))
    refine = int(opts.get("refine", 1))
    repeats = int(opts.get("repeats", 3))
    mesh = refined(refine) if refine > 1 else []
    wp.CPU_LIMIT = 600.0
    os.makedirs(report, exist_ok=True)
    rows = []
    t0 = time.time()
    for scene in scenes:
        path = os.path.join(scene_dir, f"paper_{scene}.toml")
        if mesh and scene.endswith("modal"):
            raise SystemExit("--refine applies to the node scenes (coupled, uncoupled)")
        tag = scene + (f"_refine{refine}" if mesh else "")
        ref = wp.run_flexmech(flexmech, path, os.path.join(work, f"{tag}_ref"),
                              mesh + [f"integrator.accuracy={REF_ACCURACY}"], DURATION, 3600.0)
        peak = max(abs(v) for v in ref["v"]) if ref["v"] else math.nan
        print(f"{scene}: reference cpu {ref['cpu']:.3g} s, {ref['steps']} steps, peak {peak:.6g} m", flush=True)
        # (the explicit rows stand beside the paper mesh only: on a refined mesh the
        # reference is the explicit run)
        runs = [] if mesh else [(lab, ov, None) for lab, ov in EXPLICIT.get(scene, [])]
        runs += [(f"generalized-alpha rho {rho:g} h {h:g}",
                  ['integrator.type="generalized-alpha"', f"integrator.fixed_step={h}", f"integrator.rho_inf={rho}"]
                  # every output time ends a step: rows no closer than the step
                  + ([f"run.output_interval={h}"] if h > 1e-4 else []), h)
                 for h in steps]
        # Newton tolerance (accuracy) 1e-4 instead of the scene's 1e-6, and no numerical
        # damping (rho_inf = 1), at one step each
        for h in EXTRA_STEPS.get(scene, []):
            base = ['integrator.type="generalized-alpha"', f"integrator.fixed_step={h}"] + \
                   ([f"run.output_interval={h}"] if h > 1e-4 else [])
            runs.append((f"generalized-alpha rho {rho:g} h {h:g} accuracy 1e-4",
                         base + [f"integrator.rho_inf={rho}", "integrator.accuracy=1e-4"], h))
            runs.append((f"generalized-alpha rho 1 h {h:g}", base + ["integrator.rho_inf=1.0"], h))
            if scene.endswith("modal"):  # the modal Jacobian stays good: kept, one evaluation a step
                runs.append((f"generalized-alpha rho {rho:g} h {h:g} accuracy 3e-3 Jacobian kept",
                             base + [f"integrator.rho_inf={rho}", "integrator.accuracy=3e-3",
                                     "integrator.jacobian_refresh_steps=1000"], h))
        # Each run `repeats` times, its CPU the least (deterministic runs: the same
        # rows; a shared machine's load only adds time), the runs swept in turn.
        results = {label: [] for label, _, _ in runs}
        for k in range(repeats):
            for label, ov, h in runs:
                out = os.path.join(work, f"{tag}_" + label.replace(" ", "_") + (f"_r{k}" if k else ""))
                results[label].append(wp.run_flexmech(flexmech, path, out, mesh + ov, DURATION))
        for label, ov, h in runs:
            out = os.path.join(work, f"{tag}_" + label.replace(" ", "_"))
            r = dict(results[label][0])
            r["cpu"] = min(x["cpu"] for x in results[label])
            e = wp.rel_error(r, ref, DURATION)
            integ = record(out)
            row = {"scene": tag, "label": label, "fixed_step": h, "status": r["status"], "cpu": r["cpu"],
                   "cpu_runs": [x["cpu"] for x in results[label]],
                   "cpu_over_simulated": r["cpu"] / DURATION if math.isfinite(r["cpu"]) else math.nan,
                   "steps": r["steps"], "realizations": r["realizations"],
                   "newton_iterations": integ.get("newton_iterations", 0),
                   "jacobian_evaluations": integ.get("jacobian_evaluations", 0),
                   "e_time": e, "failure": r["failure"][:200]}
            rows.append(row)
            print(f"  {label:36s} {r['status']:9s} cpu {r['cpu']:7.2f} s  steps {r['steps']:6d}  "
                  f"realizations {r['realizations']:7d}  newton {row['newton_iterations']:6d}  "
                  f"J {row['jacobian_evaluations']:4d}  e {wp.fmt(e)}", flush=True)
        rows.append({"scene": tag, "label": "reference", "cpu": ref["cpu"], "steps": ref["steps"],
                     "realizations": ref["realizations"], "peak": peak})
    json.dump({"duration_s": DURATION, "reference_accuracy": REF_ACCURACY, "rho_inf": rho, "refine": refine,
               "mesh_overrides": mesh, "rows": rows,
               "wall_s": time.time() - t0}, open(os.path.join(report, "generalized_alpha.json"), "w"), indent=1,
              default=str)
    md = ["# Generalized-alpha over the full 0.2 s (alpha_study.py)", "",
          f"rho_inf = {rho:g}. e = max |v - v_ref| / max |v_ref|, v_ref the same scene at rk-merson accuracy "
          f"{REF_ACCURACY:g} (integrator error only). CPU: thread CPU of the run on a 2-core machine shared with "
          f"other work, the least of {repeats} runs (every run in generalized_alpha.json).", "",
          "| scene | run | status | CPU [s] | CPU / simulated | steps | realizations | Newton it. | Jacobians | e |",
          "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["label"] == "reference":
            md.append(f"| {r['scene']} | reference (rk-merson {REF_ACCURACY:g}) | completed | {wp.fmt(r['cpu'])} | "
                      f"{wp.fmt(r['cpu'] / DURATION)} | {r['steps']} | {r['realizations']} | - | - | peak "
                      f"{wp.fmt(r['peak'], '.6g')} m |")
            continue
        md.append(f"| {r['scene']} | {r['label']} | {r['status']} | {wp.fmt(r['cpu'])} | "
                  f"{wp.fmt(r['cpu_over_simulated'])} | {r['steps']} | {r['realizations']} | "
                  f"{r['newton_iterations']} | {r['jacobian_evaluations']} | {wp.fmt(r['e_time'])} |")
    for scene in sorted({r["scene"] for r in rows}, key=[r["scene"] for r in rows].index):
        ok = [r for r in rows if r["scene"] == scene and r["label"].startswith("generalized-alpha")
              and math.isfinite(r.get("e_time", math.nan)) and r["e_time"] <= TARGET]
        best = min(ok, key=lambda r: r["cpu"]) if ok else None
        md.append("")
        md.append(f"{scene}: cheapest generalized-alpha run within {TARGET:g}: " +
                  (f"{best['label']}, {best['cpu']:.2f} s CPU = {best['cpu'] / DURATION:.1f} x simulated time"
                   if best else "none"))
    open(os.path.join(report, "generalized_alpha.md"), "w").write("\n".join(md) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
