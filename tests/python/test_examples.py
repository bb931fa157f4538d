"""The Python examples (examples/python) run to the end on short windows and write
their plots."""
import os
import subprocess
import sys

import pytest

EXAMPLES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "python")


def run_example(name, *args):
    done = subprocess.run([sys.executable, os.path.join(EXAMPLES, name), *map(str, args)], capture_output=True,
                          text=True, timeout=280, env=os.environ)
    assert done.returncode == 0, done.stdout + done.stderr
    return done.stdout


def test_coupled_vs_uncoupled(tmp_path):
    out = run_example("coupled_vs_uncoupled.py", "--duration", "0.004", "--out", tmp_path)
    assert "coupled:" in out and "uncoupled:" in out and "peak |tip_v_m|" in out
    assert (tmp_path / "tip_coupled_vs_uncoupled.png").stat().st_size > 5000


def test_parameter_sweep(tmp_path):
    out = run_example("parameter_sweep.py", "--duration", "0.002", "--jobs", "2", "--out", tmp_path)
    assert out.count("e-") >= 4  # one row of numbers per stiffness
    assert (tmp_path / "summary.csv").exists() and (tmp_path / "peak_vs_bearing_k.png").exists()


def test_tutorial(tmp_path):
    out = run_example("tutorial.py", "--duration", "0.003", "--out", tmp_path)
    assert "a bad override is refused" in out and "4. run: completed" in out
    for png in ("campbell.png", "mode_shapes.png", "timeseries.png", "spectrum.png"):
        assert (tmp_path / png).stat().st_size > 5000, png
