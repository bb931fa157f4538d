"""flexmech run --visualize: a clear failure without a display or with an unusable
one (exit code 4, nothing run, no hang), and on a virtual display (Xvfb, when
xvfb-run is installed) every output row is shown in Simbody's visualizer.

usage: test_flexmech_visualize.py FLEXMECH_EXE SCENES_DIR
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

from flexmech_cli_testing import Checks, rows

exe, scenes = sys.argv[1], sys.argv[2]
t = Checks(exe)
scene = os.path.join(scenes, "paper_uncoupled.toml")
short = ["--set", "run.duration=0.002", "--set", "run.output_interval=0.0005"]


def run(args, env_changes, launcher=(), timeout=120):
    env = dict(os.environ)
    for k, v in env_changes.items():
        if v is None:
            env.pop(k, None)
        else:
            env[k] = v
    r = subprocess.run([*launcher, exe, *args], capture_output=True, text=True, env=env, timeout=timeout)
    return r.returncode, r.stdout + r.stderr


with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "headless")
    code, msg = run(["run", scene, "-o", out, "--visualize", *short], {"DISPLAY": None})
    t.check(code == 4, f"no DISPLAY: exit code 4 (got {code})")
    t.check("DISPLAY is not set" in msg and "xvfb-run" in msg, "no DISPLAY: the message says why and what to do")
    t.check(not os.path.exists(os.path.join(out, "run.csv")), "no DISPLAY: nothing run")

    code, msg = run(["run", scene, "-o", out, "--visualize", "--magnify", "0", *short], {"DISPLAY": None})
    t.check(code == 2, f"--magnify 0: exit code 2 (got {code})")

    # A display that does not exist: the visualizer program cannot open it and
    # exits; flexmech must say so and stop, not wait on its pipe.
    code, msg = run(["run", scene, "-o", out, "--visualize", *short], {"DISPLAY": ":917"}, timeout=90)
    t.check(code == 4, f"unusable DISPLAY: exit code 4 (got {code})")
    t.check("visualizer" in msg, "unusable DISPLAY: the message names the visualizer")

    if shutil.which("xvfb-run"):
        out = os.path.join(tmp, "xvfb")
        code, msg = run(["run", scene, "-o", out, "--visualize", "--magnify", "200", *short], {},
                        launcher=["xvfb-run", "-a", "-s", "-screen 0 640x480x24"], timeout=300)
        t.check(code == 0, f"Xvfb: run completes (exit {code}): {msg[-400:]}")
        if code == 0:
            record = json.load(open(os.path.join(out, "record.json")))
            n_rows = len(rows(os.path.join(out, "run.csv"))) - 1
            viz = record.get("visualizer", {})
            t.check(viz.get("frames_shown") == n_rows and n_rows > 0,
                    f"Xvfb: every row shown ({viz.get('frames_shown')} frames, {n_rows} rows)")
            t.check(viz.get("window_lost") is False, "Xvfb: the window stayed open")
            t.check(viz.get("magnification") == 200, "Xvfb: the record states the magnification")
    else:
        print("skip Xvfb part: xvfb-run is not installed")

sys.exit(t.finish())
