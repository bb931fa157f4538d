#!/usr/bin/python3
"""Faults during a run, against the README's promise (exit 1, every row kept, the record
says when and why): SIGTERM part way (Slurm's time limit) and SIGINT in a sweep, an
output that cannot be written (/dev/full, a folder in the way), and a CPU limit on a
run whose output intervals need few steps each; a Newton solve that does not converge
(the sliding joint's, generalized-alpha's).

   test_flexmech_faults.py FLEXMECH_EXE SCENES_DIR"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

from flexmech_cli_testing import Checks, rows

EXE, SCENES = sys.argv[1], sys.argv[2]
ROTOR = os.path.join(SCENES, "paper_geared_rotor.toml")
checks = Checks(EXE)
run, check = checks.run, checks.check


def wait_for_rows(path, n, timeout=60):
    """Waits until the CSV being written has at least n lines."""
    end = time.time() + timeout
    while time.time() < end:
        if os.path.exists(path) and sum(1 for _ in open(path)) >= n:
            return True
        time.sleep(0.05)
    return False


def interrupted_run(out, sig, *args):
    # The child gets SIGINT's default disposition: a test run in the background of a
    # script inherits it ignored, and flexmech leaves an ignored signal ignored.
    p = subprocess.Popen([EXE, *args, "-o", out], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    csv_path = os.path.join(out, "run.csv") if args[0] == "run" else os.path.join(out, "point_0", "run.csv")
    started = wait_for_rows(csv_path, 20)
    p.send_signal(sig)
    stdout, stderr = p.communicate(timeout=120)
    return started, p.returncode, stdout + stderr


def valid_csv(path):
    table = rows(path)
    width = len(table[0])
    return table[0][0] == "time_s" and all(len(r) == width and all(float(c) == float(c) for c in r) for r in table[1:]), table


with tempfile.TemporaryDirectory() as d:
    # SIGTERM part way: rows kept, a record saying "interrupted" whose row count is the CSV's.
    out = os.path.join(d, "term")
    started, code, text = interrupted_run(out, signal.SIGTERM, "run", ROTOR, "--set", "run.duration=5")
    check(started, "the run wrote rows before the signal")
    record = json.load(open(os.path.join(out, "record.json")))
    ok, table = valid_csv(os.path.join(out, "run.csv"))
    check(code == 1 and "interrupted" in text, f"SIGTERM: exit 1 and a message ({code}, {text.strip()[:160]!r})")
    check(ok, "SIGTERM: the CSV is whole (one header, every row complete and numeric)")
    check(record["status"] == "interrupted" and "SIGTERM" in record["failure"],
          f"SIGTERM: the record's status is interrupted ({record['status']}, {record['failure']})")
    check(record["rows"] == len(table) - 1 and 20 <= record["rows"] < 50001,
          f"SIGTERM: the record's row count matches the CSV ({record['rows']} rows, {len(table) - 1} in the CSV)")
    check(abs(record["end_time_s"] - float(table[-1][0])) < 1e-12 and record["end_time_s"] < 5,
          f"SIGTERM: the record gives the time reached, the last row's ({record['end_time_s']})")

    # SIGINT in a sweep: the running point keeps a record marked interrupted, no new point starts.
    out = os.path.join(d, "sweep")
    started, code, text = interrupted_run(out, signal.SIGINT, "sweep", ROTOR, "--jobs", "1", "--set", "run.duration=5",
                                          "--vary", "bearing.k=1e6,1e7,1e8")
    record = json.load(open(os.path.join(out, "point_0", "record.json")))
    ok, table = valid_csv(os.path.join(out, "point_0", "run.csv"))
    check(started and code == 1 and record["status"] == "interrupted" and record["rows"] == len(table) - 1 and ok,
          f"SIGINT in a sweep: exit 1, the running point's record is interrupted with its rows ({code}, "
          f"{record['status']})")
    check(not os.path.exists(os.path.join(out, "point_2")), "SIGINT in a sweep: no new point starts")
    check(os.path.exists(os.path.join(out, "summary.csv")), "SIGINT in a sweep: the summary is still written")

    # An output that cannot be written: exit 1 naming the file, never "N rows".
    full = os.path.join(d, "full")
    os.makedirs(full)
    os.symlink("/dev/full", os.path.join(full, "run.csv"))
    code, text = run("run", ROTOR, "-o", full, "--set", "run.duration=0.001")
    record = json.load(open(os.path.join(full, "record.json")))
    check(code == 1 and os.path.join(full, "run.csv") in text and "No space left" in text and " rows, " not in text,
          f"/dev/full as run.csv: exit 1 naming the file ({code}, {text.strip()[:160]!r})")
    check(record["status"] == "failed" and record["rows"] == 0, "/dev/full: the record says failed, 0 rows kept")
    full_record = os.path.join(d, "full_record")
    os.makedirs(full_record)
    os.symlink("/dev/full", os.path.join(full_record, "record.json"))
    code, text = run("run", ROTOR, "-o", full_record, "--set", "run.duration=0.001")
    check(code == 1 and os.path.join(full_record, "record.json") in text,
          f"/dev/full as record.json: exit 1 naming the file ({code}, {text.strip()[:160]!r})")
    in_the_way = os.path.join(d, "in_the_way")
    os.makedirs(os.path.join(in_the_way, "run.csv"))
    code, text = run("run", ROTOR, "-o", in_the_way, "--set", "run.duration=0.001")
    check(code == 1 and os.path.join(in_the_way, "run.csv") in text and " rows, " not in text,
          f"a folder in the way of run.csv: exit 1 naming it ({code}, {text.strip()[:160]!r})")
    modes_full = os.path.join(d, "modes_full")
    os.makedirs(modes_full)
    os.symlink("/dev/full", os.path.join(modes_full, "modes.csv"))
    code, text = run("modes", ROTOR, "-o", modes_full)
    check(code == 1 and os.path.join(modes_full, "modes.csv") in text, f"modes into /dev/full: exit 1 naming the file ({code})")

    vtk_full = os.path.join(d, "vtk_full")
    os.makedirs(os.path.join(vtk_full, "vtk"))
    os.symlink("/dev/full", os.path.join(vtk_full, "vtk", "frame_00001.vtp"))
    code, text = run("run", ROTOR, "-o", vtk_full, "--vtk", "--set", "run.duration=0.001")
    record = json.load(open(os.path.join(vtk_full, "record.json")))
    check(code == 1 and os.path.join(vtk_full, "vtk", "frame_00001.vtp") in text and record["status"] == "failed",
          f"a VTK frame that cannot be written: exit 1 naming it ({code}, {text.strip()[:160]!r})")
    sweep_full = os.path.join(d, "sweep_full")
    os.makedirs(sweep_full)
    os.symlink("/dev/full", os.path.join(sweep_full, "summary.csv"))
    code, text = run("sweep", ROTOR, "-o", sweep_full, "--set", "run.duration=0.001", "--vary", "bearing.k=1e6")
    check(code == 1 and os.path.join(sweep_full, "summary.csv") in text,
          f"a sweep whose summary cannot be written: exit 1 naming it ({code}, {text.strip()[-160:]!r})")

    # cpu_limit on a run whose intervals need a few steps each (it was checked only inside
    # intervals of more than 50 steps): 2000 intervals of 1e-5 s, far more CPU than 0.2 s.
    out = os.path.join(d, "cpu")
    t0 = time.time()
    code, text = run("run", ROTOR, "-o", out, "--set", "run.duration=0.02", "--set", "run.output_interval=1e-5",
                     "--set", "run.cpu_limit=0.2", "--set", "gear_pairs[0].transmission_error[0].amplitude=9e-5")
    record = json.load(open(os.path.join(out, "record.json")))
    check(code == 1 and "CPU limit of 0.2 s" in record["failure"] and record["end_time_s"] < 0.02,
          f"cpu_limit holds when each interval needs few steps ({code}, {record['failure'][:100]}, "
          f"{time.time() - t0:.1f} s)")

    # Issue 14: a Newton solve that does not converge is a failure (exit 1, rows kept), never
    # a result. The sliding joint's station solve: RK4 just above its stability limit on a
    # 24-element node rod (h omega_max = 3) blows the rod up within 2 ms and the station
    # s + u(s) = X has no solution any more.
    UNCOUPLED = os.path.join(SCENES, "paper_uncoupled.toml")
    out = os.path.join(d, "joint_newton")
    code, text = run("run", UNCOUPLED, "-o", out, "--set", "mechanism.rod.elements=24", "--set", "run.duration=0.005",
                     "--set", 'integrator.type="rk4-fixed"', "--set", "integrator.fixed_step=1.25e-5")
    record = json.load(open(os.path.join(out, "record.json")))
    ok, table = valid_csv(os.path.join(out, "run.csv"))
    check(code == 1 and record["status"] == "failed" and "sliding joint: the station where the pin meets the rod did "
          "not converge" in record["failure"] and ok and len(table) - 1 == record["rows"] > 1,
          f"the joint's station solve not converging: exit 1, rows kept ({code}, {record['rows']} rows, "
          f"{record['failure'][:120]!r})")
    # The generalized-alpha stepper's own Newton solve: without numerical damping
    # (rho_inf = 1) and at 2e-3 s the coupled node scene's unresolved modes (h omega ~ 500)
    # make it diverge at 8 ms, with a fresh Jacobian. (At 2e-4 s it diverged at 11 ms until
    # the stepper's predictor started each solve from the linearized step; it converges now.)
    out = os.path.join(d, "alpha_newton")
    code, text = run("run", os.path.join(SCENES, "paper_coupled.toml"), "-o", out, "--set", "run.duration=0.02",
                     "--set", 'integrator.type="generalized-alpha"', "--set", "integrator.fixed_step=2e-3",
                     "--set", "run.output_interval=2e-3", "--set", "integrator.rho_inf=1.0")
    record = json.load(open(os.path.join(out, "record.json")))
    ok, table = valid_csv(os.path.join(out, "run.csv"))
    check(code == 1 and "generalized-alpha: the Newton solve did not converge at t = " in record["failure"] and ok
          and len(table) - 1 == record["rows"] > 1 and record["integrator"]["newton_iterations"] > 0,
          f"generalized-alpha's Newton solve not converging: exit 1, rows kept ({code}, {record['rows']} rows, "
          f"{record['failure'][:120]!r})")

sys.exit(checks.finish())
