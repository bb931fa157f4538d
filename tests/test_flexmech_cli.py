#!/usr/bin/python3
"""The flexmech command: exit codes, records, bit-for-bit reruns from a record, and
failures that keep their rows.   test_flexmech_cli.py FLEXMECH_EXE SCENES_DIR"""
import json
import os
import sys
import tempfile

from flexmech_cli_testing import Checks, rows, text

EXE, SCENES = sys.argv[1], sys.argv[2]
ROTOR = os.path.join(SCENES, "paper_geared_rotor.toml")
checks = Checks(EXE)
run, check = checks.run, checks.check

with tempfile.TemporaryDirectory() as d:
    a, b, c = (os.path.join(d, x) for x in "abc")
    excite = ["--set", "run.duration=0.01", "--set", "gear_pairs[0].transmission_error[0].amplitude=9e-5"]
    code, out = run("run", ROTOR, "-o", a, *excite)
    check(code == 0, f"run exits 0 ({out.strip()[:200]})")
    record = json.load(open(os.path.join(a, "record.json")))
    check(record["status"] == "completed" and record["rows"] == 101, "record: completed, 101 rows")
    check(record["integrator"]["steps_taken"] > 0 and record["cpu_time_s"] > 0, "record: integrator statistics and CPU time")
    check(record["overrides"] == ["run.duration=0.01", "gear_pairs[0].transmission_error[0].amplitude=9e-5"],
          "record: the overrides")
    check(len(rows(os.path.join(a, "run.csv"))) == 102, "CSV: header and 101 rows")
    code, _ = run("run", os.path.join(a, "record.json"), "-o", b)
    check(code == 0 and text(os.path.join(a, "run.csv")) == text(os.path.join(b, "run.csv")),
          "the record, fed back as a scene, reproduces the run bit for bit")

    v = os.path.join(d, "vtk_run")
    code, out = run("run", ROTOR, "-o", v, "--vtk", "--set", "run.duration=0.002", "--set", "run.output_interval=0.0005")
    frames = sorted(f for f in os.listdir(os.path.join(v, "vtk")) if f.endswith(".vtp"))
    pvd = open(os.path.join(v, "vtk", "frame.pvd")).read()
    check(code == 0 and len(frames) == 5 and pvd.count("<DataSet") == 5 and 'NumberOfPoints="11"' in
          open(os.path.join(v, "vtk", frames[0])).read(), "run --vtk writes 5 frames of 11 nodes and a .pvd index")

    # A run that fails part way: fixed-step RK4 far beyond the stability limit.
    code, out = run("run", ROTOR, "-o", c, "--set", "integrator.type=\"rk4-fixed\"",
                    "--set", "integrator.fixed_step=1e-3", "--set", "run.duration=0.2",
                    "--set", "gear_pairs[0].transmission_error[0].amplitude=9e-5")
    failed = json.load(open(os.path.join(c, "record.json")))
    check(code == 1 and failed["status"] == "failed" and "at t = " in failed["failure"],
          f"a diverging run exits 1 with the time of failure ({failed['failure'][:120]})")
    check(failed["integrator"]["fixed_step_used_s"] == 1e-4 and "the step used is 0.0001 s" in out,
          "a fixed step beyond the output interval: the record gives the step used (issue 15)")
    kept = rows(os.path.join(c, "run.csv"))
    check(len(kept) - 1 == failed["rows"] and failed["rows"] >= 2, f"its {failed['rows']} rows are kept")

    bad = os.path.join(os.path.dirname(SCENES), "..", "tests", "scenes", "malformed", "03_negative_youngs_modulus.toml")
    bad = os.path.normpath(bad)
    code, out = run("run", bad, "-o", d)
    check(code == 2 and bad + ":" in out and "must be positive" in out, "a malformed scene exits 2 naming file and line")
    code, out = run("run", ROTOR, "--set", "bearing.k", "-o", d)
    check(code == 2 and "expected path=value" in out, "a malformed override exits 2")
    code, out = run("frobnicate", ROTOR)
    check(code == 2, "an unknown command exits 2")

    code, out = run("modes", ROTOR, "-o", d, "--count", "10")
    check(code == 0 and len(rows(os.path.join(d, "modes.csv"))) == 11, "modes writes ten modes")
    table = rows(os.path.join(d, "modes.csv"))
    torsional = [r for r in table[1:] if r[-1] == "torsional"]
    check(table[0][-1] == "type" and torsional and all(r[4] == "none" for r in torsional),
          "modes labels each mode's type; a torsional mode has no whirl")
    coupled = os.path.join(SCENES, "paper_coupled.toml")
    code, out = run("modes", coupled, "-o", d, "--count", "12", "--crank-angle", "30")
    table = rows(os.path.join(d, "modes.csv"))
    record = json.load(open(os.path.join(d, "modes_record.json")))
    check(code == 0 and len(table) == 13 and "location" in table[0] and "rod" in text(os.path.join(d, "modes.csv"))
          and abs(record["crank_angle_deg"] - 30) < 1e-9, "modes on the coupled scene: 12 modes at 30 deg, labelled rotor or rod")
    code, out = run("modes", ROTOR, "-o", d, "--crank-angle", "30")
    check(code == 2 and "no [mechanism]" in out, "--crank-angle on a scene without a mechanism exits 2")
    code, out = run("campbell", ROTOR, "-o", d, "--speeds", "0:200:3", "--count", "6", "--orders", "1,28")
    check(code == 0 and len(rows(os.path.join(d, "campbell.csv"))) == 1 + 3 * 6, "campbell writes 3 speeds x 6 modes")
    check(os.path.exists(os.path.join(d, "critical_speeds.csv")), "campbell writes critical speeds")
    # Issue 15: each mode's type, and no critical speeds of modes damped beyond a resonance.
    table = rows(os.path.join(d, "campbell.csv"))
    crit = rows(os.path.join(d, "critical_speeds.csv"))
    check(table[0][-1] == "type" and {r[-1] for r in table[1:]} <= {"lateral", "torsional", "axial", "other"}
          and "torsional" in {r[-1] for r in table[1:]}, "campbell labels modes lateral or torsional")
    check(crit[0][-2:] == ["type", "damping_ratio"] and all(float(r[-1]) <= 0.5 for r in crit[1:]),
          "critical speeds carry the mode type and only modes damped at most 0.5")
    # A published pair whose base radii match 328:23 teeth to 1.7e-4 (not 1e-9) is accepted.
    code, out = run("modes", ROTOR, "-o", d, "--set", "gear_pairs[0].gear1.teeth=328",
                    "--set", "gear_pairs[0].gear2.teeth=23", "--set", "gear_pairs[0].gear1.base_radius=0.5086",
                    "--set", "gear_pairs[0].gear2.base_radius=0.03567")
    check(code == 0, f"gear base radii within 0.1 % of the tooth ratio are accepted ({out.strip()[-160:]})")
    code, out = run("modes", ROTOR, "-o", d, "--set", "gear_pairs[0].gear2.base_radius=0.0446")
    check(code == 2 and "to within 0.1 %" in out, "base radii 0.2 % off the tooth ratio are refused, naming the tolerance")
    code, out = run("campbell", ROTOR, "-o", d, "--speeds", "200:0:3")
    check(code == 2 and "is not A:B:N" in out, "bad --speeds exits 2")

# Issue 17: `flexmech response` against the damped Jeffcott rotor's closed form,
# derived here (one dof: k the mid-span Timoshenko stiffness in series with the two
# bearings k_b + i w c_b, M the disk plus 17/35 of the shaft, c the disk's damper;
# the scene and its assumptions: tests/scenes/jeffcott_unbalance.toml and
# test_SceneModel.cpp's Jeffcott tests).
import cmath
import math
JEFFCOTT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "scenes", "jeffcott_unbalance.toml")
with tempfile.TemporaryDirectory() as d:
    code, out = run("response", JEFFCOTT, "--speeds", "60:400:681", "--shaft", "rotor", "--station", "0.25", "-o", d)
    check(code == 0, f"response exits 0 ({out.strip()[-200:]})")
    table = rows(os.path.join(d, "response.csv"))
    check(table[0] == ["speed_rad_s", "frequency_rad_s", "v_amplitude_m", "v_phase_deg", "w_amplitude_m", "w_phase_deg"],
          "response.csv header")
    E, G, rho, kappa, r, L, kb, cb, cd, me, mdisk = 207e9, 79.5e9, 7800, 0.886, 0.01, 0.5, 1e8, 800, 1400, 1e-4, 20
    A, I = math.pi * r * r, math.pi * r ** 4 / 4
    M = mdisk + 17 / 35 * rho * A * L
    flex = L ** 3 / (48 * E * I) + L / (4 * kappa * G * A)
    worst_amp, worst_phase, peak = 0, 0, None
    for row in table[1:]:
        w, amp, phase = float(row[0]), float(row[2]), float(row[3])
        X = me * w * w * cmath.exp(1j * math.radians(30)) / (1 / (flex + 1 / (2 * (kb + 1j * w * cb))) - M * w * w + 1j * w * cd)
        worst_amp = max(worst_amp, abs(amp / abs(X) - 1))
        worst_phase = max(worst_phase, abs((phase - math.degrees(cmath.phase(X)) + 180) % 360 - 180))
        if peak is None or amp > peak[1]:
            peak = (w, amp)
    k = 1 / (flex + 1 / (2 * kb))
    zeta = cd / (2 * math.sqrt(k * M))
    peak_ref = math.sqrt(k / M) / math.sqrt(1 - 2 * zeta * zeta)
    check(worst_amp < 2e-3 and worst_phase < 0.2,
          f"response agrees with the Jeffcott closed form (worst {worst_amp * 100:.3f} %, {worst_phase:.3f} deg)")
    check(abs(peak[0] - peak_ref) <= 0.5, f"response peaks at the closed form's {peak_ref:.2f} rad/s (got {peak[0]})")
    record = json.load(open(os.path.join(d, "response_record.json")))
    check(record["command"] == "response" and record["peak"]["speed_rad_s"] == peak[0], "response_record.json")
    code, out = run("response", JEFFCOTT, "--speeds", "60:400:5", "--shaft", "rotor", "--station", "0.2", "-o",
                    os.path.join(d, "x"))
    check(code == 2 and "'--station'" in out and not os.path.exists(os.path.join(d, "x")),
          "a station that is not a node exits 2, naming --station, and writes nothing")
    code, out = run("response", ROTOR, "--speeds", "60:400:5", "--shaft", "driving", "--station", "0.127", "-o",
                    os.path.join(d, "y"))
    check(code == 2 and "no [[unbalances]]" in out, "a scene without unbalances exits 2")

# [[drives]], [[loads]] and work probes (issue 17) through the command: the columns,
# the energy balance read off the CSV, a bit-for-bit rerun from the record (the work
# meters are z states of the record's scene), and the modal analyses of such a scene.
with tempfile.TemporaryDirectory() as d:
    DRIVE = '[drive]\ntype = "prescribed-speed"\nshaft = "rotor"\nstation = 0.0\nspeed = 120.0\n'
    scene_text = open(JEFFCOTT).read()
    check(DRIVE in scene_text, "jeffcott_unbalance.toml has its [drive] block")
    scene_text = scene_text.replace(DRIVE, '[[drives]]\ntype = "prescribed-speed"\nshaft = "rotor"\nstation = 0.25\n'
                                    'times = [0.0, 0.02]\nspeeds = [120.0, 160.0]\n')
    scene_text += ('\n[[loads]]\ntype = "torque"\nshaft = "rotor"\nstation = 0.5\ntorque = 2.0\n'
                   '[[loads]]\ntype = "damper"\nshaft = "rotor"\nstation = 0.0\nc = 0.01\n'
                   '[[probes]]\nkind = "energy"\n' +
                   "".join(f'[[probes]]\nkind = "work"\nquantity = "{q}"\n'
                           for q in ["drives", "loads", "excitation", "dissipation"]))
    path = os.path.join(d, "loads.toml")
    open(path, "w").write(scene_text)
    a, b = os.path.join(d, "a"), os.path.join(d, "b")
    code, out = run("run", path, "-o", a, "--set", "run.duration=0.03", "--set", "integrator.constraint_tolerance=1e-12")
    check(code == 0, f"a scene with [[drives]] and [[loads]] runs ({out.strip()[-200:]})")
    table = rows(os.path.join(a, "run.csv"))
    col = {name: i for i, name in enumerate(table[0])}
    check(all(c in col for c in ["work_drives_J", "work_loads_J", "work_excitation_J", "work_dissipation_J"]),
          f"run.csv has the work columns ({table[0]})")
    first, last = table[1], table[-1]
    W = float(last[col["work_drives_J"]])
    balance = (W + float(last[col["work_excitation_J"]]) - float(last[col["work_dissipation_J"]]) -
               float(last[col["work_loads_J"]]) -
               (float(last[col["total_energy_J"]]) - float(first[col["total_energy_J"]])))
    check(W > 0 and abs(balance) < 1e-7 * W,
          f"drives + excitation = E(t) - E(0) + dissipation + loads from the CSV (residual {balance:.3e} J of {W:.4g} J)")
    code, _ = run("run", os.path.join(a, "record.json"), "-o", b)
    check(code == 0 and text(os.path.join(a, "run.csv")) == text(os.path.join(b, "run.csv")),
          "the record of a run with work probes reproduces it bit for bit")
    code, out = run("modes", path, "--speed", "150", "--count", "4", "-o", os.path.join(d, "m"))
    check(code == 0, f"modes of a scene with a speed profile and loads exits 0 ({out.strip()[-200:]})")

sys.exit(checks.finish())
