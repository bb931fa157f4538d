"""Shared fixtures of the Python module's tests (run by CTest: `python3 -m pytest`
with PYTHONPATH at the build's package directory, FLEXMECH_CLI the flexmech
command and FLEXMECH_SCENES examples/scenes)."""
import os
import subprocess

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))


@pytest.fixture(scope="session")
def scenes():
    """examples/scenes."""
    return os.environ.get("FLEXMECH_SCENES", os.path.join(ROOT, "examples", "scenes"))


@pytest.fixture(scope="session")
def malformed():
    """tests/scenes/malformed: the CLI's corpus of bad scenes."""
    return os.path.join(ROOT, "tests", "scenes", "malformed")


@pytest.fixture(scope="session")
def cli():
    """A function running the flexmech command: cli("run", scene, ...) -> CompletedProcess."""
    exe = os.environ.get("FLEXMECH_CLI", os.path.join(ROOT, "build", "plugin", "cli", "flexmech"))
    if not os.path.exists(exe):
        pytest.fail(f"the flexmech command is not at {exe} (set FLEXMECH_CLI)")

    def run(*args):
        return subprocess.run([exe, *map(str, args)], capture_output=True, text=True, timeout=600)

    return run
