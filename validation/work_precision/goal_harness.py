#!/usr/bin/python3
"""The speed goal of issue 8, measured side by side in one run: the paper's coupled
scene, 0.2 s simulated, tip v within 1e-3 of its peak value, in no more CPU time
than simulated time, and at least 20x faster than the hand-rolled RK4 of the
paper's own formulation (validation/reference, program reference_run) at the
same error.

Each formulation's error is measured against its own converged solution over
the full 0.2 s (the two formulations differ by discretisation, about 0.3 % in the
peak, validation/reference/README.md, so neither is the other's reference):
  Simbody:      rk-merson at accuracy REF_ACCURACY, same mesh (6 rod elements);
  hand-rolled:  RK4 at h = RK4_REF_STEP.
e = max_t |v - v_ref| / max_t |v_ref| over the 1e-4 s output rows (tip v in the
paper's rod frame). Then, for each side, the cheapest run with e <= 1e-3 is
taken, and the script prints CPU(Simbody) / 0.2 s and CPU(RK4) / CPU(Simbody).

With --modal the Simbody side is the modal scene (paper_coupled_modal.toml,
issue 13), its reference the converged modal model of modal_trade.py, and the
report goes to goal_modal.{md,json}.

usage: goal_harness.py FLEXMECH REFERENCE_RUN SCENE_DIR WORKDIR REPORTDIR [--modal]
"""
import json
import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import work_precision as wp  # noqa: E402

DURATION = 0.2
TARGET = 1e-3
REF_ACCURACY = 1e-9
RK4_REF_STEP = 2.5e-6
RK4_STEPS = [7e-6, 6e-6, 5e-6]
REPEATS = 3
CANDIDATES = [
    ("rk-merson 1e-6 (scene default)", ['integrator.type="rk-merson"', "integrator.accuracy=1e-6"]),
    ("rk-merson 1e-4", ['integrator.type="rk-merson"', "integrator.accuracy=1e-4"]),
    ("rk-merson 1e-3", ['integrator.type="rk-merson"', "integrator.accuracy=1e-3"]),
    ("rk3 1e-3", ['integrator.type="rk3"', "integrator.accuracy=1e-3"]),
    ("cpodes-2 1e-3", ['integrator.type="cpodes"', "integrator.order_limit=2", "integrator.accuracy=1e-3"]),
    # stiffness-bound steps (h omega_max ~ 3 for rk-merson): fixed steps just inside the limit, no rejections
    ("rk-merson fixed 1.2e-5", ['integrator.type="rk-merson"', "integrator.fixed_step=1.2e-5"]),
    ("rk4-fixed (runner) 1e-5", ['integrator.type="rk4-fixed"', "integrator.fixed_step=1e-5"]),
    # implicit (issue 14), not held by omega_max: the step set by accuracy alone
    ("generalized-alpha 2e-4", ['integrator.type="generalized-alpha"', "integrator.fixed_step=2e-4",
                                "run.output_interval=2e-4"]),
    ("generalized-alpha 1e-4", ['integrator.type="generalized-alpha"', "integrator.fixed_step=1e-4"]),
]
MODAL_REFERENCE = ["mechanism.rod.modes=12", "shafts[0].modes=6", "shafts[1].modes=6",
                   "mechanism.rod.basis_elements=80", "shafts[0].basis_elements=80", "shafts[1].basis_elements=80",
                   "run.output_interval=1e-4"]
MODAL_CANDIDATES = [
    ("modal scene default (rod 6 modes, shafts 1 mode, rk-merson 1e-6, rows every 2e-4 s)", []),
    ("modal, rk-merson 1e-3", ["integrator.accuracy=1e-3"]),
    ("modal, shafts 0 modes, rk-merson 1e-3", ["shafts[0].modes=0", "shafts[1].modes=0", "integrator.accuracy=1e-3"]),
    ("modal, rod 4 modes, shafts 0 modes, rk-merson 1e-3", ["mechanism.rod.modes=4", "shafts[0].modes=0",
                                                            "shafts[1].modes=0", "integrator.accuracy=1e-3"]),
    ("modal, rod 8 modes, rk-merson 1e-5", ["mechanism.rod.modes=8", "integrator.accuracy=1e-5"]),
    ("modal, rod 8 modes, rk4-fixed 1.5e-4", ["mechanism.rod.modes=8", 'integrator.type="rk4-fixed"',
                                              "integrator.fixed_step=1.5e-4", "run.output_interval=1.5e-4"]),
    ("modal, generalized-alpha 2e-4", ['integrator.type="generalized-alpha"', "integrator.fixed_step=2e-4"]),
    # just inside classical RK4's stability limit on the modal scene's highest mode
    # (2.7 kHz: 2.83 / 1.71e4 rad/s = 1.65e-4 s; 1.8e-4 s blows up), a row every step so
    # that each step's first stage is the row's realization
    ("modal, rod 4 modes, shafts 0 modes, rk4-fixed 1.6e-4",
     ["mechanism.rod.modes=4", "shafts[0].modes=0", "shafts[1].modes=0", 'integrator.type="rk4-fixed"',
      "integrator.fixed_step=1.6e-4", "run.output_interval=1.6e-4"]),
    # implicit: not held by that mode; 2e-4 s is as long as its second-order error allows with
    # 8 rod modes, and the modal scene's Jacobian stays good for hundreds of steps
    ("modal, rod 8 modes, shafts 0 modes, generalized-alpha 2e-4, Jacobian kept 400 steps",
     ["mechanism.rod.modes=8", "shafts[0].modes=0", "shafts[1].modes=0", 'integrator.type="generalized-alpha"',
      "integrator.fixed_step=2e-4", "run.output_interval=2e-4", "integrator.accuracy=1e-3",
      "integrator.jacobian_refresh_steps=400"]),
    # the same with the Newton predictor's linearization (one evaluation per step, so the
    # accuracy of 3e-3 is met without a second iteration) and the Jacobian of the start kept
    ("modal, rod 8 modes, shafts 0 modes, generalized-alpha 2e-4, accuracy 3e-3, Jacobian kept 1000 steps",
     ["mechanism.rod.modes=8", "shafts[0].modes=0", "shafts[1].modes=0", 'integrator.type="generalized-alpha"',
      "integrator.fixed_step=2e-4", "run.output_interval=2e-4", "integrator.accuracy=3e-3",
      "integrator.jacobian_refresh_steps=1000"]),
]


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    flexmech, reference_run, scene_dir, work, report = args[:5]
    modal = "--modal" in argv
    os.makedirs(report, exist_ok=True)
    wp.CPU_LIMIT = 600.0
    scene = os.path.join(scene_dir, "paper_coupled_modal.toml" if modal else "paper_coupled.toml")
    t0 = time.time()
    ref = wp.run_flexmech(flexmech, scene, os.path.join(work, "goal_simbody_ref" + ("_modal" if modal else "")),
                          (MODAL_REFERENCE if modal else []) + [f"integrator.accuracy={REF_ACCURACY}"], DURATION)
    rows = []
    # Every run REPEATS times on both sides, its CPU the least (the runs are
    # deterministic, so the rows are the same; load on a shared machine only adds
    # time), the candidates swept REPEATS times rather than each repeated at once.
    candidates = MODAL_CANDIDATES if modal else CANDIDATES
    runs = {label: [] for label, _ in candidates}
    for k in range(REPEATS):
        for label, ov in candidates:
            safe = "goal_" + label.replace(" ", "_").replace("(", "").replace(")", "") + (f"_r{k}" if k else "")
            runs[label].append(wp.run_flexmech(flexmech, scene, os.path.join(work, safe), ov, DURATION))
    for label, ov in candidates:
        r = runs[label][0]
        cpu = min(x["cpu"] for x in runs[label])
        e = wp.rel_error(r, ref, DURATION)
        rows.append({"side": "Simbody", "label": label, "cpu": cpu, "cpu_runs": [x["cpu"] for x in runs[label]],
                     "steps": r["steps"], "e": e, "status": r["status"]})
        print(f"Simbody   {label:32s} cpu {cpu:7.2f} s  steps {r['steps']:7d}  e {e:.3g}", flush=True)
    rk4ref = wp.run_reference(reference_run, "coupled", os.path.join(work, "goal_rk4_ref"), RK4_REF_STEP, DURATION)
    for h in RK4_STEPS:
        rs = [wp.run_reference(reference_run, "coupled", os.path.join(work, f"goal_rk4_{h:g}" + (f"_r{k}" if k else "")),
                               h, DURATION) for k in range(REPEATS)]
        r = rs[0]
        cpu = min(x["cpu"] for x in rs)
        e = wp.rel_error(r, rk4ref, DURATION)
        rows.append({"side": "hand-rolled RK4", "label": f"RK4 h = {h:g} s", "cpu": cpu,
                     "cpu_runs": [x["cpu"] for x in rs], "steps": r["steps"],
                     "e": e, "status": "completed" if math.isfinite(e) else "unstable"})
        print(f"RK4       h = {h:<28g} cpu {cpu:7.2f} s  steps {r['steps']:7d}  e {e:.3g}", flush=True)

    def best(side):
        ok = [r for r in rows if r["side"] == side and math.isfinite(r["e"]) and r["e"] <= TARGET]
        return min(ok, key=lambda r: r["cpu"]) if ok else None

    s, k = best("Simbody"), best("hand-rolled RK4")
    peak = max(abs(v) for v in ref["v"])
    result = {"duration_s": DURATION, "target_error": TARGET, "simbody_reference": {"accuracy": REF_ACCURACY,
              "cpu_s": ref["cpu"], "peak_tip_v_m": peak}, "rk4_reference": {"step_s": RK4_REF_STEP, "cpu_s": rk4ref["cpu"],
              "peak_tip_v_m": max(abs(v) for v in rk4ref["v"])}, "runs": rows, "best_simbody": s, "best_rk4": k,
              "wall_s": time.time() - t0}
    lines = ["# Speed goal: coupled scene, 0.2 s, tip v within 1e-3 of its peak (goal_harness.py)", "",
             f"Simbody reference: rk-merson accuracy {REF_ACCURACY:g}, {ref['cpu']:.1f} s CPU, peak tip v {peak:.6g} m. "
             f"Hand-rolled RK4 reference: h = {RK4_REF_STEP:g} s, {rk4ref['cpu']:.1f} s CPU, peak "
             f"{result['rk4_reference']['peak_tip_v_m']:.6g} m.", "",
             f"CPU: thread CPU of the time integration (the runner's; the scene's set-up, e.g. the modal bases, is not "
             f"in it), the least of {REPEATS} runs of each, the candidates swept {REPEATS} times (every run in "
             f"{'goal_modal' if modal else 'goal'}.json).", "",
             "| side | run | CPU [s] | steps | e = max abs(v - v_ref) / max abs(v_ref) |", "|---|---|---|---|---|"]
    lines += [f"| {r['side']} | {r['label']} | {r['cpu']:.2f} | {r['steps']} | {wp.fmt(r['e'])} |" for r in rows]
    if s and k:
        result["cpu_over_simulated"] = s["cpu"] / DURATION
        result["speedup_vs_rk4"] = k["cpu"] / s["cpu"]
        lines += ["", f"Cheapest Simbody run within {TARGET:g}: {s['label']}, {s['cpu']:.2f} s CPU = "
                      f"{s['cpu'] / DURATION:.1f} x simulated time (goal: <= 1).",
                  f"Cheapest hand-rolled RK4 within {TARGET:g}: {k['label']}, {k['cpu']:.2f} s CPU.",
                  f"Ratio CPU(RK4) / CPU(Simbody) = {k['cpu'] / s['cpu']:.2f} (goal: >= 20)."]
    print("\n".join(lines[-3:]))
    stem = "goal_modal" if modal else "goal"
    if modal:
        lines[2] = "Simbody side: the modal scene; its reference the converged modal model (" + ", ".join(MODAL_REFERENCE) + \
                   "). " + lines[2]
    json.dump(result, open(os.path.join(report, stem + ".json"), "w"), indent=1, default=str)
    open(os.path.join(report, stem + ".md"), "w").write("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
