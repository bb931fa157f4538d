#!/usr/bin/python3
"""Stability at the extremes (issue 8): every point of a parameter grid must end
either in a result with a bounded constraint residual, a plausible energy balance
and no NaN in run.csv, or in a clear failure message with the documented exit
code -- never a NaN, a hang or a crash.

The grid varies one parameter at a time around the paper's coupled scene
(examples/scenes/paper_coupled.toml), not the full tensor product (a product of
eight axes would be ~10^5 runs). Each point is one `flexmech run` with
`--set` overrides, a short window (--duration) and a per-point CPU limit
(run.cpu_limit, SimulationRunner.h) plus a wall-clock guard of this script
(a point that outlives it is reported as a HANG, which is a bug).

Checks of a point that completed (exit 0):
  - run.csv has no 'nan'/'inf' cell;
  - max |joint_residual_m| <= RESIDUAL_BOUND (the sliding joint's position
    error; the integrator projects to constraint_tolerance 1e-8 relative);
  - energy balance: with W(t) = integral of drive_power_W (trapezoid on the
    output rows), B(t) = E(t) - E(0) - W(t) is the work of the dampers (<= 0)
    plus the work of the transmission error (either sign). Undamped and
    without TE: |B| <= ENERGY_TOL * scale; damped without TE: B <= ENERGY_TOL
    * scale (dampers only remove energy); with TE: not checked (reported).
    scale = max(max|W|, max E - min E, 1e-12 J).
Checks of a point that failed: exit code 1 (run failed part way, record
marked failed with a non-empty message) or 2 (bad input, message on stderr),
never 3 (internal error), a signal, or a wall-clock timeout.

usage:
  stability.py FLEXMECH SCENE_DIR OUT [--reduced] [--duration s] [--cpu-limit s] [--report DIR]
--reduced: the CI grid (a few points, 2 ms each); exits 1 if any check fails.
"""
import csv
import json
import math
import os
import subprocess
import sys
import time

RESIDUAL_BOUND = 1e-6  # m
ENERGY_TOL = 2e-2      # relative to the energy scale of the run (trapezoid on 1e-4 s rows)
LG = 0.59997           # pivot distance l_g of the paper's scene [m]


def full_grid():
    """(axis, label, overrides, expectation). expectation: 'ok', 'fail' or 'any'."""
    g = []
    for k in ["1e4", "1e5", "1e6", "1e8", "1e10", "1e12"]:
        g.append(("bearing k [N/m]", k, [f"bearing.k={k}"], "any"))
    for c in ["0", "100", "3000", "1e5"]:
        g.append(("bearing c [N s/m]", c, [f"bearing.c={c}"], "any"))
    for k in ["1e5", "1e6", "1e8", "1e9", "1e10"]:
        g.append(("mesh k [N/m]", k, [f"gear_pairs[0].mesh_stiffness={k}"], "any"))
    for r in [1e-4, 1e-3, 1e-2, 0.1, 0.5]:
        g.append(("crank l_c / l_g", f"{r:g}", [f"mechanism.crank.length={r * LG:.9g}"], "any"))
    # l_c = 0.9 l_g needs a rod longer than l_g + l_c = 1.14 m: with L = 1 m it is bad input.
    g.append(("crank l_c / l_g", "0.9 (L = 1.2 m)",
              [f"mechanism.crank.length={0.9 * LG:.9g}", "mechanism.rod.length=1.2"], "any"))
    g.append(("crank l_c / l_g", "0.9 (L = 1 m)", [f"mechanism.crank.length={0.9 * LG:.9g}"], "fail"))
    g.append(("crank l_c / l_g", "1.0 (crank = pivot)", [f"mechanism.crank.length={LG:.9g}"], "fail"))
    for r in ["0.002", "0.005", "0.0185", "0.04", "0.06"]:
        g.append(("shaft radius [m]", r, [f"sections.shaft.radius={r}"], "any"))
    for n in ["1", "2", "6", "16", "32", "64"]:
        g.append(("rod elements", n, [f"mechanism.rod.elements={n}"], "any"))
    for w in ["1", "100", "500", "CRIT", "2000"]:
        g.append(("speed [rad/s]", w, [f"drive.speed={w}"], "any"))
    for e in ["0", "1e-5", "1e-4", "1e-3"]:
        g.append(("transmission error [m]", e, [f"gear_pairs[0].transmission_error[0].amplitude={e}"], "any"))
    g.append(("tolerance", "accuracy 1e-14", ["integrator.accuracy=1e-14"], "any"))
    g.append(("tolerance", "constraint tol 1e-15", ["integrator.constraint_tolerance=1e-15"], "any"))
    # Long run: 100 revolutions, undamped (bearings, mesh), free drive (no work in
    # or out: the total energy must stay constant), at 2000 rad/s to keep it
    # affordable (100 revolutions = 0.314 s); the drive-power probe becomes a
    # kinetic-energy probe (a free drive has no power to report).
    g.append(("long run", "100 rev at 2000 rad/s, undamped, free drive",
              ["bearing.c=0", "gear_pairs[0].mesh_damping=0", 'drive.type="free"', "drive.speed=2000",
               'probes[13].kind="energy"', 'probes[13].quantity="kinetic"'], "ok",
              {"duration": 100 * 2 * math.pi / 2000, "cpu_limit": 900, "long": True}))
    return g


def reduced_grid():
    return [
        ("baseline", "paper", [], "ok"),
        ("bearing k [N/m]", "1e12", ["bearing.k=1e12"], "any"),
        ("bearing c [N s/m]", "0", ["bearing.c=0", "gear_pairs[0].mesh_damping=0"], "ok"),
        ("mesh k [N/m]", "1e10", ["gear_pairs[0].mesh_stiffness=1e10"], "any"),
        ("crank l_c / l_g", "1e-4", [f"mechanism.crank.length={1e-4 * LG:.9g}"], "any"),
        ("rod elements", "1", ["mechanism.rod.elements=1"], "any"),
        ("shaft radius [m]", "0.002", ["sections.shaft.radius=0.002"], "any"),
        ("speed [rad/s]", "2000", ["drive.speed=2000"], "any"),
        ("transmission error [m]", "1e-3", ["gear_pairs[0].transmission_error[0].amplitude=1e-3"], "any"),
        # expected to fail clearly: an impossible tolerance (ends by Simbody or by the CPU limit) ...
        ("tolerance", "accuracy 1e-30", ["integrator.accuracy=1e-30"], "fail"),
        # ... and a crank as long as the pivot distance (bad input, nothing run)
        ("crank l_c / l_g", "1.0", [f"mechanism.crank.length={LG:.9g}"], "fail"),
    ]


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def check_point(flexmech, scene, out, overrides, duration, cpu_limit, wall_limit):
    os.makedirs(out, exist_ok=True)
    cmd = [flexmech, "run", scene, "-o", out, "--set", f"run.duration={duration}",
           "--set", f"run.cpu_limit={cpu_limit}"]
    for o in overrides:
        cmd += ["--set", o]
    t0 = time.time()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=wall_limit)
        code, stderr = p.returncode, p.stderr
    except subprocess.TimeoutExpired:
        return {"outcome": "HANG", "exit": None, "message": f"no end after {wall_limit} s wall clock",
                "wall_s": time.time() - t0}
    r = {"exit": code, "wall_s": time.time() - t0, "message": "", "cpu_s": math.nan, "end_time_s": math.nan,
         "steps": None, "max_residual_m": math.nan, "energy_balance": math.nan, "energy_check": "",
         "peak_tip_v_m": math.nan, "nan_cells": 0}
    rec_path = os.path.join(out, "record.json")
    record = json.load(open(rec_path)) if os.path.exists(rec_path) and code in (0, 1) else {}
    if record:
        r["cpu_s"] = record.get("cpu_time_s", math.nan)
        r["end_time_s"] = record.get("end_time_s", math.nan)
        r["steps"] = record.get("integrator", {}).get("steps_taken")
    csv_path = os.path.join(out, "run.csv")
    if code in (0, 1) and os.path.exists(csv_path):
        head, rows = read_csv(csv_path)
        r["nan_cells"] = sum(1 for row in rows for c in row if c.strip().lower() in ("nan", "-nan", "inf", "-inf"))
        if code == 0 and rows:
            col = {n: i for i, n in enumerate(head)}
            num = [[float(c) for c in row] for row in rows]
            if "joint_residual_m" in col:
                r["max_residual_m"] = max(abs(x[col["joint_residual_m"]]) for x in num)
            if "tip_v_m" in col:
                r["peak_tip_v_m"] = max(abs(x[col["tip_v_m"]]) for x in num)
            if "total_energy_J" in col:
                t = [x[0] for x in num]
                E = [x[col["total_energy_J"]] for x in num]
                P = [x[col["drive_power_W"]] if "drive_power_W" in col else 0.0 for x in num]
                r["energy_drift_J"] = E[-1] - E[0]
                r["energy_drift_rel_E0"] = (E[-1] - E[0]) / abs(E[0]) if E[0] else math.nan
                r["max_abs_energy_change_rel_E0"] = max(abs(e - E[0]) for e in E) / abs(E[0]) if E[0] else math.nan
                W = [0.0]
                for i in range(1, len(t)):
                    W.append(W[-1] + 0.5 * (P[i] + P[i - 1]) * (t[i] - t[i - 1]))
                B = [E[i] - E[0] - W[i] for i in range(len(t))]
                # Scale: the work that flows, or the energy that oscillates; with no
                # drive (free) the kinetic energy of the spin (E(0)).
                scale = max(max(abs(w) for w in W), max(E) - min(E), 1e-12) if "drive_power_W" in col else abs(E[0])
                r["energy_balance"] = max(B, key=abs) / scale
                r["energy_scale_J"] = scale
    if code == 0:
        r["outcome"] = "ok"
    elif code == 1:
        r["outcome"] = "failed"
        r["message"] = record.get("failure", "") if record else ""
        if not r["message"]:
            r["message"] = stderr.strip()
    elif code == 2:
        r["outcome"] = "bad input"
        r["message"] = stderr.strip()
    else:
        r["outcome"] = "CRASH" if code < 0 else "INTERNAL ERROR"
        r["message"] = f"exit {code}: {stderr.strip()[-300:]}"
    return r


def judge(r, overrides, expectation):
    """Returns a list of problems (empty = the point behaves as required)."""
    problems = []
    if r["outcome"] in ("HANG", "CRASH", "INTERNAL ERROR"):
        problems.append(r["outcome"] + ": " + r["message"])
        return problems
    if r["nan_cells"]:
        problems.append(f"{r['nan_cells']} NaN/inf cells in run.csv")
    if r["outcome"] == "ok":
        if expectation == "fail":
            problems.append("expected a clear failure, got a result")
        if not (r["max_residual_m"] <= RESIDUAL_BOUND):
            problems.append(f"joint residual {r['max_residual_m']:.3g} m > {RESIDUAL_BOUND:g}")
        te = any("transmission_error" in o and not o.endswith("=0") for o in overrides)
        undamped = any(o == "bearing.c=0" for o in overrides) and any(o == "gear_pairs[0].mesh_damping=0" for o in overrides)
        b = r["energy_balance"]
        if te:
            r["energy_check"] = "n/a (TE does work)"
        elif math.isnan(b):
            r["energy_check"] = "n/a"
        elif undamped:
            r["energy_check"] = "conserved" if abs(b) <= ENERGY_TOL else "VIOLATED"
        else:
            r["energy_check"] = "dissipative" if b <= ENERGY_TOL else "VIOLATED (energy created)"
        if r["energy_check"].startswith("VIOLATED"):
            problems.append(f"energy balance {b:.3g} ({r['energy_check']})")
    else:
        if expectation == "ok":
            problems.append("expected a result, got: " + r["message"][:200])
        if not r["message"].strip():
            problems.append("failure without a message")
        if r["outcome"] == "failed" and r["exit"] != 1:
            problems.append(f"exit code {r['exit']}")
    return problems


def critical_speed(flexmech, scene_dir, out):
    """First forward-whirl critical speed (order 1) of the paper's geared rotor below 3000 rad/s (every
    crossing, also of heavily damped modes, as the study was measured: --max-damping-ratio 1)."""
    d = os.path.join(out, "campbell")
    subprocess.run([flexmech, "campbell", os.path.join(scene_dir, "paper_geared_rotor.toml"), "--speeds",
                    "0:3000:31", "--orders", "1", "--max-damping-ratio", "1", "-o", d], capture_output=True, text=True, check=True)
    with open(os.path.join(d, "critical_speeds.csv")) as f:
        rows = list(csv.DictReader(f))
    speeds = sorted(float(r["speed_rad_s"]) for r in rows if float(r["speed_rad_s"]) > 0)
    return speeds[0] if speeds else None


def write_markdown(report):
    """summary.md: the summary table of summary.csv (also: stability.py --markdown REPORTDIR)."""
    with open(os.path.join(report, "summary.csv")) as f:
        rows = list(csv.DictReader(f))
    cols = ["axis", "value", "outcome", "exit", "cpu_s", "end_time_s", "steps", "max_residual_m", "energy_balance_rel",
            "energy_check", "max_abs_energy_change_rel_E0", "peak_tip_v_m", "nan_cells", "problems", "message"]
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for r in rows:
        lines.append("| " + " | ".join(r.get(c, "").replace("|", "/")[:160] for c in cols) + " |")
    open(os.path.join(report, "summary.md"), "w").write("\n".join(lines) + "\n")


def main(argv):
    if len(argv) == 3 and argv[1] == "--markdown":
        write_markdown(argv[2])
        return 0
    args = [a for a in argv[1:] if not a.startswith("--")]
    opts = {}
    i = 1
    while i < len(argv):
        if argv[i].startswith("--"):
            key = argv[i][2:]
            if key == "reduced":
                opts[key] = True
            else:
                opts[key] = argv[i + 1]
                args.remove(argv[i + 1])
                i += 1
        i += 1
    flexmech, scene_dir, out = args[:3]
    reduced = opts.get("reduced", False)
    duration = float(opts.get("duration", 0.002 if reduced else 0.02))
    cpu_limit = float(opts.get("cpu-limit", 3 if reduced else 60))
    wall_limit = 5 * cpu_limit + 60
    scene = os.path.join(scene_dir, "paper_coupled.toml")
    grid = reduced_grid() if reduced else full_grid()
    crit = None
    if any("CRIT" in o for _, _, ov, _ in grid for o in ov):
        crit = critical_speed(flexmech, scene_dir, out)
        grid = [(g[0], (f"{crit:.0f} (critical, order 1)" if g[1] == "CRIT" else g[1]),
                 [o.replace("CRIT", f"{crit:.6g}") for o in g[2]]) + tuple(g[3:]) for g in grid if crit or g[1] != "CRIT"]
    results = []
    failures = 0
    for k, entry in enumerate(grid):
        axis, label, overrides, expectation = entry[:4]
        extra = entry[4] if len(entry) > 4 else {}
        d, lim = extra.get("duration", duration), extra.get("cpu_limit", cpu_limit)
        r = check_point(flexmech, scene, os.path.join(out, f"point_{k}"), overrides, d, lim, 5 * lim + 60)
        problems = judge(r, overrides, expectation)
        failures += bool(problems)
        r.update({"point": k, "axis": axis, "value": label, "overrides": overrides, "expectation": expectation,
                  "problems": problems})
        results.append(r)
        print(f"[{k + 1}/{len(grid)}] {axis} = {label}: {r['outcome']}"
              f" cpu {r.get('cpu_s', math.nan):.3g} s, residual {r.get('max_residual_m', math.nan):.3g} m,"
              f" energy {r.get('energy_balance', math.nan):.3g} {r.get('energy_check', '')}"
              f"{' | ' + r['message'][:140] if r['message'] else ''}"
              f"{' | PROBLEM: ' + '; '.join(problems) if problems else ''}", flush=True)
    summary = {"scene": scene, "duration_s": duration, "cpu_limit_s": cpu_limit, "wall_limit_s": wall_limit,
               "residual_bound_m": RESIDUAL_BOUND, "energy_tol": ENERGY_TOL, "critical_speed_rad_s": crit,
               "points": results, "points_with_problems": failures}
    report = opts.get("report")
    if report:
        os.makedirs(report, exist_ok=True)
        json.dump(summary, open(os.path.join(report, "stability.json"), "w"), indent=1, default=str)
        with open(os.path.join(report, "summary.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["point", "axis", "value", "outcome", "exit", "cpu_s", "end_time_s", "steps",
                        "max_residual_m", "energy_balance_rel", "energy_check", "max_abs_energy_change_rel_E0", "peak_tip_v_m", "nan_cells",
                        "problems", "message"])
            for r in results:
                w.writerow([r["point"], r["axis"], r["value"], r["outcome"], r["exit"], f"{r.get('cpu_s', math.nan):.4g}",
                            f"{r.get('end_time_s', math.nan):.6g}", r.get("steps"),
                            f"{r.get('max_residual_m', math.nan):.3g}", f"{r.get('energy_balance', math.nan):.3g}",
                            r.get("energy_check", ""), f"{r.get('max_abs_energy_change_rel_E0', math.nan):.3g}",
                            f"{r.get('peak_tip_v_m', math.nan):.5g}", r["nan_cells"],
                            "; ".join(r["problems"]), " ".join(r["message"].split())[:300]])
        write_markdown(report)
    print(f"stability: {len(results)} points, {failures} with problems")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
