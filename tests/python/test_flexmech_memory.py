"""A thousand short runs in one process do not grow its resident set (issue 18).

Each run builds a Simbody system from the scene, integrates a few steps and
returns numpy arrays and a record; whatever any of it leaks per run shows up
here, multiplied by 900. The bound: 4 MB of growth between run 100 (allocator
pools and caches are warm by then) and run 1000, i.e. at most ~4.5 kB a run
(keeping every RunResult alive, about 5.6 kB each, already exceeds it).
Measured on the 2-core CI machine: see README ("Python").
"""
import os

import flexmech

RUNS = 1000
WARM = 100
BOUND_MB = 4.0

# One shaft of two elements on two bearings, driven at a prescribed speed: the
# smallest scene that exercises the whole run path (scene, model, integrator,
# probes, record). Three rows a run.
TINY = """
[scene]
name = "tiny"
[materials.steel]
E = 207e9
G = 79.5e9
density = 7800
[sections.shaft]
shape = "solid-circle"
radius = 0.0185
[[shafts]]
name = "s"
stations = [0.0, 0.127, 0.254]
material = "steel"
section = "shaft"
coordinates = "paper5"
origin = [0.0, 0.0, 0.0]
[bearing]
k = 1e6
c = 3000
[[bearings]]
shaft = "s"
station = 0.0
[[bearings]]
shaft = "s"
station = 0.254
[drive]
type = "prescribed-speed"
shaft = "s"
station = 0.0
speed = 100.0
[integrator]
type = "rk-merson"
accuracy = 1e-6
[run]
duration = 2e-4
output_interval = 1e-4
[[probes]]
kind = "node"
shaft = "s"
station = 0.127
dof = "uy"
[[probes]]
kind = "energy"
quantity = "total"
"""


def resident_mb():
    """The resident set now [MB] (/proc/self/statm counts pages)."""
    with open("/proc/self/statm") as f:
        pages = int(f.read().split()[1])
    return pages * os.sysconf("SC_PAGE_SIZE") / 2**20


def test_a_thousand_short_runs_do_not_grow_the_resident_set():
    scene = flexmech.loads(TINY, name="tiny.toml")
    rss = {}
    calls = []
    for i in range(1, RUNS + 1):
        # Every other run with a progress callback: the path that takes the GIL back.
        r = scene.run(progress=calls.append if i % 2 else None)
        assert r.status == "completed" and r.rows == 3
        if i in (WARM, RUNS):
            rss[i] = resident_mb()
    assert len(calls) == 3 * RUNS // 2
    growth = rss[RUNS] - rss[WARM]
    print(f"resident set: {rss[WARM]:.1f} MB after {WARM} runs, {rss[RUNS]:.1f} MB after {RUNS} runs "
          f"(growth {growth:.2f} MB, bound {BOUND_MB} MB)")
    assert growth < BOUND_MB
