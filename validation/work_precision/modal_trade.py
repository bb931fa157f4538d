#!/usr/bin/python3
"""The representation axis of the speed/accuracy trade (issue 13): modal bodies on the
paper's coupled scene over the full 0.2 s, against converged solutions.

Each point is one `flexmech run` of examples/scenes/paper_coupled_modal.toml with
overrides: rod modes carried, the shafts' modes (0: rigid modes and static
corrections only), the basis mesh, static corrections on or off, the output
interval (each output point ends a step) and the integrator and its tolerance. Its tip v (paper frame, `tip_v_m`) is
compared with two converged solutions computed in the same run of this script:

  e_modal  against the modal model itself, converged: rod 12 modes, shafts 6
           modes each (to beyond 10 kHz), 80-element bases, rk-merson at 1e-10 (a
           decade below the tightest point, so each point's e is its own error);
  e_nodes  against the node-body model with 12 rod elements at rk-merson 1e-9
           (the lumped-mass mesh of paper_coupled.toml refined; the shafts keep
           the paper's 9 elements).
e = max_t |v - v_ref| / max_t |v_ref| over each run's rows (the references'
rows are every 1e-4 s and interpolated). Points, both fronts
(CPU against e_modal and against e_nodes), and the node model's own scene default
are written to REPORTDIR/modal_trade.{csv,json,md}.

usage: modal_trade.py FLEXMECH SCENE_DIR WORKDIR REPORTDIR
"""
import csv
import json
import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import work_precision as wp  # noqa: E402

DURATION = 0.2
REPEATS = 3
CONVERGED_MODAL = ["mechanism.rod.modes=12", "shafts[0].modes=6", "shafts[1].modes=6",
                   "mechanism.rod.basis_elements=80", "shafts[0].basis_elements=80", "shafts[1].basis_elements=80",
                   "integrator.accuracy=1e-10", "run.output_interval=1e-4"]
CONVERGED_NODES = ["mechanism.rod.elements=12", "integrator.accuracy=1e-9"]
INTEGRATORS = [
    ("rk-merson 1e-3", ['integrator.type="rk-merson"', "integrator.accuracy=1e-3"]),
    ("rk-merson 1e-5", ['integrator.type="rk-merson"', "integrator.accuracy=1e-5"]),
    ("rk4-fixed 1.5e-4", ['integrator.type="rk4-fixed"', "integrator.fixed_step=1.5e-4", "run.output_interval=1.5e-4"]),
]


def grid():
    for rod in (3, 4, 6, 8):
        for shaft in (0, 1, 3):
            for label, integ in INTEGRATORS:
                yield (f"rod {rod} modes, shafts {shaft} modes, {label}",
                       [f"mechanism.rod.modes={rod}", f"shafts[0].modes={shaft}", f"shafts[1].modes={shaft}"] + integ,
                       {"rod_modes": rod, "shaft_modes": shaft, "integrator": label, "static_corrections": True})
    base = ["mechanism.rod.modes=6", "shafts[0].modes=1", "shafts[1].modes=1"]
    yield ("rod 6 modes, shafts 1 mode, no static corrections, rk-merson 1e-5",
           base + ["mechanism.rod.static_corrections=false", "shafts[0].static_corrections=false",
                   "shafts[1].static_corrections=false"] + INTEGRATORS[1][1],
           {"rod_modes": 6, "shaft_modes": 1, "integrator": "rk-merson 1e-5", "static_corrections": False})
    yield ("rod 6 modes, shafts 1 mode, 20-element bases, rk-merson 1e-5",
           base + ["mechanism.rod.basis_elements=20", "shafts[0].basis_elements=20", "shafts[1].basis_elements=20"]
           + INTEGRATORS[1][1],
           {"rod_modes": 6, "shaft_modes": 1, "integrator": "rk-merson 1e-5", "static_corrections": True,
            "basis_elements": 20})
    yield ("rod 6 modes, shafts 1 mode, output every 1e-4 s, rk-merson 1e-5", base + ["run.output_interval=1e-4"]
           + INTEGRATORS[1][1], {"rod_modes": 6, "shaft_modes": 1, "integrator": "rk-merson 1e-5", "static_corrections": True})
    # The fast end: generalized-alpha (implicit, second order) at steps above the
    # explicit methods' stability limit (the 2.4 kHz gear-mesh mode holds them near
    # 2e-4 s); its Newton tolerance loose (accuracy 1e-4), rows at every step. At
    # 1e-3 s (five steps per period of the rod's 200 Hz content) it is the quick
    # look: percent-level error for a fifth of the explicit cost. The modal scene's
    # Jacobian stays good for hundreds of steps, so it is kept 400 (GeneralizedAlphaStepper.h).
    # Then two with the Newton tolerance at 3e-3 and the start's Jacobian kept over the
    # run: the stepper's predictor makes one evaluation a step enough there.
    plain = [(rod, h, "1e-4", 400, "") for rod, h in [(3, 1e-3), (3, 5e-4), (3, 3e-4), (4, 1e-3), (4, 5e-4),
                                                      (4, 3e-4), (8, 2e-4)]]
    kept = [(rod, h, "3e-3", 1000, ", accuracy 3e-3, Jacobian kept") for rod, h in [(4, 5e-4), (8, 2e-4)]]
    for rod, h, accuracy, refresh, tag in plain + kept:
        yield (f"rod {rod} modes, shafts 0 modes, generalized-alpha h {h:g}{tag}",
               [f"mechanism.rod.modes={rod}", "shafts[0].modes=0", "shafts[1].modes=0",
                'integrator.type="generalized-alpha"', f"integrator.fixed_step={h}", f"integrator.accuracy={accuracy}",
                f"integrator.jacobian_refresh_steps={refresh}", f"run.output_interval={h}"],
               {"rod_modes": rod, "shaft_modes": 0,
                "integrator": f"generalized-alpha h {h:g}" + (f" accuracy {accuracy}" if tag else ""),
                "static_corrections": True})
    # The accurate end of the trade: the reference's own coordinates at looser
    # tolerances, down to 1e-9 (a user who wants tip v to 1e-7 of its peak).
    for accuracy in (1e-6, 1e-7, 1e-8, 3e-9, 1e-9):
        yield (f"rod 12 modes, shafts 6 modes, 80-element bases, rk-merson {accuracy:g}",
               CONVERGED_MODAL[:6] + [f"integrator.accuracy={accuracy}"],
               {"rod_modes": 12, "shaft_modes": 6, "integrator": f"rk-merson {accuracy:g}", "static_corrections": True,
                "basis_elements": 80})


def main(argv):
    flexmech, scene_dir, work, report = argv[1:5]
    os.makedirs(report, exist_ok=True)
    wp.CPU_LIMIT = 900.0
    modal = os.path.join(scene_dir, "paper_coupled_modal.toml")
    nodes = os.path.join(scene_dir, "paper_coupled.toml")
    t0 = time.time()
    ref_modal = wp.run_flexmech(flexmech, modal, os.path.join(work, "ref_modal"), CONVERGED_MODAL, DURATION)
    # The reference's own error: the same coordinates at a tolerance 3x tighter still.
    ref_check = wp.run_flexmech(flexmech, modal, os.path.join(work, "ref_modal_check"),
                                CONVERGED_MODAL[:6] + ["integrator.accuracy=3e-11", "run.output_interval=1e-4"], DURATION)
    ref_nodes = wp.run_flexmech(flexmech, nodes, os.path.join(work, "ref_nodes12"), CONVERGED_NODES, DURATION)
    default_nodes = wp.run_flexmech(flexmech, nodes, os.path.join(work, "nodes_default"), [], DURATION)
    print(f"references: modal {ref_modal['cpu']:.1f} s, nodes-12 {ref_nodes['cpu']:.1f} s; their difference "
          f"{wp.rel_error(ref_modal, ref_nodes, DURATION):.3g}", flush=True)
    points = []
    items = list(grid())
    # Every point REPEATS times, its CPU the least: the machine is shared, and a
    # neighbour's load only ever adds time (the runs are deterministic: same rows).
    # The grid is swept REPEATS times rather than each point repeated at once, so that
    # a slow spell of the machine does not fall on all runs of one point.
    runs = {label: [] for label, _, _ in items}
    for k in range(REPEATS):
        for label, overrides, _ in items:
            safe = "".join(c if c.isalnum() else "_" for c in label) + (f"_r{k}" if k else "")
            runs[label].append(wp.run_flexmech(flexmech, modal, os.path.join(work, safe), overrides, DURATION))
    for label, overrides, axes in items:
        r = runs[label][0]
        p = dict(axes, label=label, cpu=min(x["cpu"] for x in runs[label]), cpu_runs=[x["cpu"] for x in runs[label]],
                 steps=r["steps"], status=r["status"],
                 e_modal=wp.rel_error(r, ref_modal, DURATION), e_nodes=wp.rel_error(r, ref_nodes, DURATION))
        points.append(p)
        print(f"{label:70s} cpu {p['cpu']:6.2f} s steps {p['steps']:6d} e_modal {p['e_modal']:.3g} "
              f"e_nodes {p['e_nodes']:.3g}", flush=True)
    node_point = {"label": "node bodies, paper_coupled.toml default (rk-merson 1e-6)", "cpu": default_nodes["cpu"],
                  "steps": default_nodes["steps"], "e_modal": wp.rel_error(default_nodes, ref_modal, DURATION),
                  "e_nodes": wp.rel_error(default_nodes, ref_nodes, DURATION)}

    def front(key):
        pts = [dict(p, e=p[key]) for p in points]
        return [points[i]["label"] for i in wp.pareto(pts)]

    result = {"duration_s": DURATION, "references": {
        "modal": {"overrides": CONVERGED_MODAL, "cpu_s": ref_modal["cpu"], "peak_tip_v_m": max(abs(v) for v in ref_modal["v"])},
        "nodes12": {"overrides": CONVERGED_NODES, "cpu_s": ref_nodes["cpu"], "peak_tip_v_m": max(abs(v) for v in ref_nodes["v"])},
        "modal_vs_nodes12": wp.rel_error(ref_modal, ref_nodes, DURATION),
        "modal_vs_tighter": wp.rel_error(ref_modal, ref_check, DURATION)},
        "node_default": node_point, "points": points, "front_modal": front("e_modal"), "front_nodes": front("e_nodes"),
        "wall_s": time.time() - t0}
    json.dump(result, open(os.path.join(report, "modal_trade.json"), "w"), indent=1, default=str)
    with open(os.path.join(report, "modal_trade.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["label", "rod_modes", "shaft_modes", "integrator", "static_corrections",
                                          "basis_elements", "cpu", "steps", "status", "e_modal", "e_nodes"])
        w.writeheader()
        for p in points:
            w.writerow({k: p.get(k, "") for k in w.fieldnames})
    lines = ["# Modal bodies: speed against accuracy, coupled scene, 0.2 s (modal_trade.py)", "",
             f"Converged modal reference ({', '.join(CONVERGED_MODAL)}): {ref_modal['cpu']:.1f} s CPU, peak tip v "
             f"{result['references']['modal']['peak_tip_v_m']:.6g} m. Converged node reference "
             f"({', '.join(CONVERGED_NODES)}): {ref_nodes['cpu']:.1f} s CPU, peak {result['references']['nodes12']['peak_tip_v_m']:.6g} m. "
             f"They differ by e = {result['references']['modal_vs_nodes12']:.3g}. The modal reference differs from the "
             f"same coordinates at rk-merson 3e-11 by e = {result['references']['modal_vs_tighter']:.3g}: each point's "
             "e_modal is its own error to about that.", "",
             f"Node bodies at the scene default: {node_point['cpu']:.2f} s CPU, e_modal {wp.fmt(node_point['e_modal'])}, "
             f"e_nodes {wp.fmt(node_point['e_nodes'])}.", "",
             f"CPU: the least of {REPEATS} runs of each point, the grid swept {REPEATS} times (every run in "
             "modal_trade.json).", "",
             "| run | CPU [s] | CPU / simulated | steps | e_modal | e_nodes |", "|---|---|---|---|---|---|"]
    for p in points:
        lines.append(f"| {p['label']} | {p['cpu']:.2f} | {p['cpu'] / DURATION:.1f} | {p['steps']} | {wp.fmt(p['e_modal'])} | "
                     f"{wp.fmt(p['e_nodes'])} |")
    by_label = {p["label"]: p for p in points}
    ends = [by_label[result["front_modal"][0]], by_label[result["front_modal"][-1]]]
    lines += ["", f"Front against the converged modal model: {len(result['front_modal'])} points from "
              f"{ends[0]['cpu']:.2f} s (e {wp.fmt(ends[0]['e_modal'])}) to {ends[1]['cpu']:.2f} s "
              f"(e {wp.fmt(ends[1]['e_modal'])}), a span of {ends[1]['cpu'] / ends[0]['cpu']:.1f} x in CPU."]
    lines += ["", "Pareto front against the converged modal model (cheapest first): " + "; ".join(result["front_modal"]),
              "", "Pareto front against the converged node model: " + "; ".join(result["front_nodes"])]
    open(os.path.join(report, "modal_trade.md"), "w").write("\n".join(lines) + "\n")
    print("\n".join(lines[-3:]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
