"""The flexmech Python module against the flexmech command (issue 18)."""
import csv
import os
import signal
import threading
import time

import numpy as np
import pytest

import flexmech

# Short windows: each run here takes well under a second. The scene as shipped has no
# excitation (its transmission error is 0): the tests that compare responses add one.
SHORT = {"run.duration": 0.005}
EXCITED = {"run.duration": 0.005, "gear_pairs[0].transmission_error[0].amplitude": 9e-5}


def read_csv_columns(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def test_run_equals_the_cli_csv_bit_for_bit(scenes, cli, tmp_path):
    scene_file = os.path.join(scenes, "paper_geared_rotor.toml")
    done = cli("run", scene_file, "--set", "run.duration=0.005", "-o", tmp_path / "cli")
    assert done.returncode == 0, done.stderr
    cli_csv = (tmp_path / "cli" / "run.csv").read_bytes()

    scene = flexmech.load(scene_file, {"run.duration": 0.005})
    on_disk = scene.run(out_dir=tmp_path / "py")
    in_memory = scene.run()
    # The file Python writes is the CLI's, byte for byte.
    assert (tmp_path / "py" / "run.csv").read_bytes() == cli_csv
    # The arrays are the CLI's numbers exactly (17 digits read back to the same doubles).
    names, rows = read_csv_columns(tmp_path / "cli" / "run.csv")
    expected = np.array([[float(x) for x in r] for r in rows])
    for result in (on_disk, in_memory):
        assert result.names == names
        assert result.status == "completed"
        assert result.data.shape == expected.shape == (51, len(names))
        assert np.array_equal(result.data, expected)
        assert result.units["time_s"] == "s" and result.units["mesh0_force_N"] == "N"
        assert np.array_equal(result.time, expected[:, 0])
    # The record: the CLI's fields, the same values apart from timings and the CSV's path.
    import json

    cli_record = json.loads((tmp_path / "cli" / "record.json").read_text())
    for key in ("status", "rows", "end_time_s", "resolved_scene", "overrides", "integrator", "flexmech_version"):
        assert in_memory.record[key] == cli_record[key], key
    assert in_memory.record["csv"] is None
    assert in_memory.statistics["steps_taken"] == cli_record["integrator"]["steps_taken"] > 0
    # A record is itself a scene, as for the CLI: its run repeats the numbers.
    rerun = flexmech.load(tmp_path / "cli" / "record.json").run()
    assert np.array_equal(rerun.data, expected)


def test_modes_equal_the_cli(scenes, cli, tmp_path):
    scene_file = os.path.join(scenes, "paper_geared_rotor.toml")
    done = cli("modes", scene_file, "--count", "8", "-o", tmp_path / "cli")
    assert done.returncode == 0, done.stderr
    modes = flexmech.modes(scene_file, count=8, out_dir=tmp_path / "py")
    assert (tmp_path / "py" / "modes.csv").read_bytes() == (tmp_path / "cli" / "modes.csv").read_bytes()
    with open(tmp_path / "cli" / "modes.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(modes) == len(rows) == 8
    np.testing.assert_allclose(modes.damped_frequency_rad_s, [float(r["damped_frequency_rad_s"]) for r in rows],
                               rtol=1e-9)
    np.testing.assert_allclose(modes.damping_ratio, [float(r["damping_ratio"]) for r in rows], rtol=1e-8, atol=1e-12)
    assert modes.whirl == [r["whirl"] for r in rows]
    assert modes.type == [r["type"] for r in rows]
    # Mode shapes: one row per mode over the rotor's coordinates, largest entry 1.
    assert modes.shapes.shape == (8, len(modes.coordinates))
    np.testing.assert_allclose(np.abs(modes.shapes).max(axis=1), 1.0, rtol=1e-12)


def test_campbell_equals_the_cli(scenes, cli, tmp_path):
    scene_file = os.path.join(scenes, "paper_geared_rotor.toml")
    done = cli("campbell", scene_file, "--speeds", "0:2000:5", "--count", "4", "--orders", "1,28",
               "-o", tmp_path / "cli")
    assert done.returncode == 0, done.stderr
    diagram = flexmech.campbell(scene_file, "0:2000:5", count=4, orders=(1, 28), out_dir=tmp_path / "py")
    for name in ("campbell.csv", "critical_speeds.csv"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert diagram.damped_frequency_rad_s.shape == (5, 4)
    with open(tmp_path / "cli" / "critical_speeds.csv", newline="") as f:
        assert len(diagram.critical_speeds) == len(list(csv.DictReader(f)))
    # The same grid given as numbers gives the same diagram.
    again = flexmech.campbell(scene_file, np.linspace(0, 2000, 5), count=4, orders=(1, 28))
    assert np.array_equal(again.damped_frequency_rad_s, diagram.damped_frequency_rad_s)


def test_an_override_reaches_the_physics(scenes):
    soft = flexmech.load(os.path.join(scenes, "paper_geared_rotor.toml"))
    stiff = soft.copy().override({"bearing.k": 1e7})
    assert soft.to_dict()["bearing"]["k"] == 1e6  # the copy's override left the original alone
    assert stiff.to_dict()["bearing"]["k"] == 1e7
    assert stiff.overrides == ["bearing.k=10000000.0"]
    # Stiffer bearings raise the lowest lateral frequency.
    f_soft = [f for f, t in zip(soft.modes(count=10).damped_frequency_rad_s, soft.modes(count=10).type)
              if t == "lateral"][0]
    f_stiff = [f for f, t in zip(stiff.modes(count=10).damped_frequency_rad_s, stiff.modes(count=10).type)
               if t == "lateral"][0]
    assert f_stiff > 1.2 * f_soft
    # ... and change the time response, which records the override.
    a = soft.copy().override(EXCITED).run()
    b = stiff.copy().override(EXCITED).run()
    assert np.max(np.abs(a["driven_n5_uy_m"])) > 0
    assert not np.array_equal(a["driven_n5_uy_m"], b["driven_n5_uy_m"])
    assert "bearing.k=10000000.0" in b.record["overrides"]
    assert "k = 10000000" in b.record["resolved_scene"] or "k = 1e+07" in b.record["resolved_scene"] \
        or "k = 1.0e7" in b.record["resolved_scene"]


def test_a_malformed_scene_raises_with_the_clis_message(malformed, cli, tmp_path):
    checked = 0
    for name in sorted(os.listdir(malformed))[:12]:
        path = os.path.join(malformed, name)
        if not name.endswith(".toml"):
            continue
        done = cli("run", path, "-o", tmp_path / name)
        assert done.returncode == 2, (name, done.stderr)
        message = done.stderr.strip().splitlines()[0]
        assert message.startswith("flexmech: ")
        with pytest.raises(flexmech.SceneError) as e:
            flexmech.load(path).check()
        # The same message as the CLI, naming the file and (when known) line and key.
        assert str(e.value) == message[len("flexmech: "):], name
        assert e.value.file == path
        assert path in str(e.value)
        checked += 1
    assert checked >= 10


def test_a_malformed_string_names_line_and_key(scenes):
    text = open(os.path.join(scenes, "paper_geared_rotor.toml")).read().replace("k = 1e6", "k = -3", 1)
    scene = flexmech.loads(text, name="inline.toml")
    with pytest.raises(flexmech.SceneError) as e:
        scene.run()
    line = 1 + text[: text.index("k = -3")].count("\n")
    assert e.value.line == line and e.value.key == "bearing.k" and e.value.file == "inline.toml"
    assert str(e.value).startswith(f"inline.toml:{line}: key 'bearing.k'")
    # An override whose table does not exist is refused at once, naming the option, as
    # --set; a new key of an existing table when the scene is checked (requireOnly).
    with pytest.raises(flexmech.SceneError, match=r"--set 'nosuch.k=1.0': the scene has no table 'nosuch'"):
        flexmech.loads(text, name="inline.toml").override({"nosuch.k": 1.0})
    with pytest.raises(flexmech.SceneError, match="bearing.kk"):
        flexmech.loads(text.replace("k = -3", "k = 1e6"), name="inline.toml").override({"bearing.kk": 1.0}).check()
    with pytest.raises(flexmech.SceneError, match=r"from --set bearing.k=-1"):
        flexmech.loads(text.replace("k = -3", "k = 1e6"), name="x.toml").override({"bearing.k": -1}).check()


def test_a_run_interrupted_from_the_callback_keeps_its_rows(scenes, tmp_path):
    scene = flexmech.load(os.path.join(scenes, "paper_geared_rotor.toml"), SHORT)
    seen = []

    def progress(t):
        seen.append(t)
        return len(seen) < 7  # False at the 7th row: stop

    r = scene.run(progress=progress, out_dir=tmp_path / "stopped")
    assert r.status == "interrupted" and r.record["status"] == "interrupted"
    assert "interrupted by the caller" in r.failure
    assert r.rows == 7 == len(r.time) and seen == list(r.time)
    # The rows kept are those of the full run, and on disk too.
    full = scene.run()
    assert np.array_equal(r.data, full.data[:7])
    names, rows = read_csv_columns(tmp_path / "stopped" / "run.csv")
    assert len(rows) == 7


def test_keyboard_interrupt_in_the_callback_stops_cleanly(scenes):
    scene = flexmech.load(os.path.join(scenes, "paper_geared_rotor.toml"), SHORT)
    calls = []

    def progress(t):
        calls.append(t)
        if len(calls) == 3:
            raise KeyboardInterrupt

    r = scene.run(progress=progress)
    assert r.status == "interrupted" and r.rows == 3
    assert "SIGINT" in r.failure


def test_ctrl_c_stops_a_run_with_the_gil_released(scenes):
    # A long window (about a minute of CPU): SIGINT from another thread 0.3 s after the
    # first row must end it early, rows kept; meanwhile that thread ran (the GIL was free
    # while Simbody integrated). The thread starts from the first row so that the
    # signal cannot arrive before the run.
    scene = flexmech.load(os.path.join(scenes, "paper_geared_rotor.toml"), {"run.duration": 5.0})
    ticks = []

    def interrupter():
        start = time.monotonic()
        while time.monotonic() - start < 0.3:
            ticks.append(1)
            time.sleep(0.005)
        os.kill(os.getpid(), signal.SIGINT)

    t = threading.Thread(target=interrupter)

    def progress(time_s):
        if not t.is_alive() and not ticks:
            t.start()

    r = scene.run(progress=progress)
    t.join()
    assert r.status == "interrupted", r.failure
    assert 0 < r.rows < 50001 and r.data.shape[0] == r.rows
    assert "SIGINT" in r.failure and r.record["status"] == "interrupted"
    assert len(ticks) > 20  # the other thread was not blocked for 0.3 s


def test_a_callback_that_raises_stops_the_run_and_raises():
    class Boom(Exception):
        pass

    def progress(t):
        raise Boom("from the callback")

    scene = flexmech.load(os.path.join(os.path.dirname(__file__), "..", "..", "examples", "scenes",
                                       "paper_geared_rotor.toml"), SHORT)
    with pytest.raises(Boom):
        scene.run(progress=progress)


def test_a_local_parallel_sweep_equals_single_runs(scenes, tmp_path):
    scene = flexmech.load(os.path.join(scenes, "paper_geared_rotor.toml"), dict(EXCITED, **{"run.duration": 0.002}))
    s = scene.sweep({"bearing.k": [1e6, 1e7]}, tmp_path / "sweep", jobs=2)
    assert s.exit_code == 0
    assert list(s["status"]) == ["completed", "completed"]
    np.testing.assert_array_equal(s["bearing.k"], [1e6, 1e7])
    single = scene.copy().override({"bearing.k": 1e7}).run()
    point = s.run_of(1)
    assert np.max(np.abs(point["driven_n5_uy_m"])) > 0
    assert np.array_equal(point["driven_n5_uy_m"], single["driven_n5_uy_m"])


def test_element_layer_beam_frequency_matches_euler_bernoulli():
    el = flexmech.element
    steel = el.Material.from_poisson(E=210e9, nu=0.3, density=7800)
    section = el.CrossSection.solid_circle(0.01)
    props = el.BeamProperties.from_material(steel, section, el.BeamTheory.EulerBernoulli)
    L = 1.0
    beam = el.BeamModel.uniform(L, 20, props)
    beam.fix(0, [el.Ux, el.Uy, el.Uz, el.Rx])
    beam.fix(beam.num_nodes - 1, [el.Uy, el.Uz])
    system = beam.assemble("consistent")
    omega, shapes = el.undamped_modes(system.M, system.K)
    # Pinned-pinned bending: omega_1 = (pi / L)^2 sqrt(EI / rho A).
    exact = (np.pi / L) ** 2 * np.sqrt(props.EIz / props.rhoA)
    bending = [w for w in omega if abs(w / exact - 1) < 0.05]
    assert bending and abs(bending[0] / exact - 1) < 1e-3
    assert shapes.shape[0] == system.M.shape[0]
    spinning = el.spinning_modes(system, 100.0)
    assert spinning[0].damped_frequency > 0 and spinning[0].whirl in ("forward", "backward", "none")


def test_plot_helpers_write_pngs(scenes, tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    scene = flexmech.load(os.path.join(scenes, "paper_geared_rotor.toml"), EXCITED)
    r = scene.run()
    m = scene.modes(count=6)
    c = scene.campbell("0:1000:3", count=4)
    outs = [tmp_path / n for n in ("ts.png", "sp.png", "cb.png", "ms.png")]
    flexmech.plots.timeseries([("run", r)], ["driven_n5_uy_m", "total_energy_J"], out=outs[0])
    flexmech.plots.spectrum(r, "driven_n5_uy_m", out=outs[1])
    flexmech.plots.campbell(c, orders=(1, 28), out=outs[2])
    flexmech.plots.mode_shapes(m, out=outs[3])
    for o in outs:
        assert o.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and o.stat().st_size > 5000, o
    with pytest.raises(KeyError, match="has no column 'nope'"):
        flexmech.plots.timeseries(r, "nope")


def test_ctrl_c_stops_a_sweep_and_later_runs_are_not_interrupted(scenes, tmp_path):
    scene = flexmech.load(os.path.join(scenes, "paper_geared_rotor.toml"), {"run.duration": 5.0})
    timer = threading.Timer(1.0, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    s = scene.sweep({"bearing.k": [1e6, 1e7, 1e8, 1e9]}, tmp_path / "sweep", jobs=2)
    timer.join()
    assert s.exit_code == 1
    statuses = list(s["status"])
    assert "completed" not in statuses and "interrupted" in statuses, statuses
    # The interrupt flag was cleared: a run afterwards completes.
    assert scene.copy().override(SHORT).run().status == "completed"


def test_mechanism_modes_at_a_crank_angle_equal_the_cli(scenes, cli, tmp_path):
    scene_file = os.path.join(scenes, "paper_coupled.toml")
    done = cli("modes", scene_file, "--crank-angle", "30", "--count", "6", "-o", tmp_path / "cli")
    assert done.returncode == 0, done.stderr
    m = flexmech.modes(scene_file, crank_angle_deg=30, count=6, out_dir=tmp_path / "py")
    for name in ("modes.csv", "modes_record.json"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert m.mechanism and m.crank_angle_deg == 30
    assert set(m.location) <= {"rotor", "rod"} and "rod" in m.location
    rod = [s for s, loc in zip(m.rod_energy_share, m.location) if loc == "rod"]
    assert min(rod) > 0.5  # a rod mode moves mostly the rod
    # A crank angle on a scene without a mechanism is refused naming the option, as the CLI.
    with pytest.raises(flexmech.SceneError, match="--crank-angle"):
        flexmech.modes(os.path.join(scenes, "paper_geared_rotor.toml"), crank_angle_deg=30)
