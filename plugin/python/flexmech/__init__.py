"""flexmech from Python: scenes, runs, modes, Campbell diagrams, sweeps and the
element layer, computed by the same C++ code as the `flexmech` command.

Units are SI throughout (m, kg, s, N, Pa, rad, rad/s), as in the scene files.

    import flexmech
    scene = flexmech.load("examples/scenes/paper_geared_rotor.toml")
    scene.override({"bearing.k": 1e7, "run.duration": 0.01})
    result = scene.run()                 # probes as numpy arrays
    result["time_s"], result.units["time_s"], result.record["status"]
    modes = scene.modes(count=6)         # frequencies, damping, whirl, shapes
    diagram = scene.campbell(speeds="0:2000:21", orders=(1, 28))

Errors in a scene raise flexmech.SceneError (a ValueError) whose message is the
CLI's ("FILE:LINE: key 'bearing.k': must be positive (got -3)"), with the
attributes file, line, key, problem and source. An output that cannot be written
raises flexmech.OutputError (an OSError).

Ctrl-C during a run stops it at the next output row: the rows so far are kept and
the result's status is "interrupted" (no KeyboardInterrupt is raised, as the CLI
exits 1 after keeping its rows). A progress callback returning False does the same.
"""
import copy as _copy
import csv as _csv
import json as _json
import math as _math
import os as _os
import tomllib as _tomllib

import numpy as _np

from . import _flexmech
from ._flexmech import OutputError, SceneError, element

__version__ = _flexmech.__version__
__all__ = ["Scene", "RunResult", "Modes", "Campbell", "SweepResult", "SceneError", "OutputError", "element",
           "load", "loads", "run", "modes", "campbell", "sweep", "unit_of", "plots"]

# Probe column suffixes (SceneModel.cpp names its probes with their unit) and the unit
# they stand for; the longest suffix that matches wins.
_UNIT_SUFFIXES = [("_m_per_s", "m/s"), ("_rad_per_s", "rad/s"), ("_N_m", "N m"), ("_J", "J"), ("_W", "W"),
                  ("_N", "N"), ("_m", "m"), ("_rad", "rad"), ("_s", "s")]


def unit_of(name):
    """The unit of a probe column from its name ("tip_v_m" -> "m"), "" if it names none."""
    for suffix, unit in _UNIT_SUFFIXES:
        if name.endswith(suffix):
            return unit
    return ""


def _toml_value(value):
    """A Python value as TOML text for an override (bool before int: True is an int)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        # repr round-trips the double; inf and nan reach the scene reader, which refuses them
        # naming the key, as it does on the command line.
        return repr(value) if _math.isfinite(value) else ("nan" if _math.isnan(value) else
                                                          ("inf" if value > 0 else "-inf"))
    if isinstance(value, str):
        return _json.dumps(value)  # a TOML basic string: JSON's escapes are TOML's
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k} = {_toml_value(v)}" for k, v in value.items()) + "}"
    if isinstance(value, (_np.floating, _np.integer)):
        return _toml_value(value.item())
    raise TypeError(f"override value {value!r}: not a number, string, bool, list or dict")


def _assignments(overrides):
    """{"bearing.k": 1e7} or ["bearing.k=1e7"] as the CLI's "path=value" strings."""
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        return [f"{k}={_toml_value(v)}" for k, v in overrides.items()]
    if isinstance(overrides, str):
        return [overrides]
    return list(overrides)


class Scene:
    """A scene file (or TOML text) with its overrides, as `flexmech --set` applies them.

    Scenes are checked when used (run, modes, ...) or by check(); a malformed file
    raises SceneError already in load()."""

    def __init__(self, document, name):
        self._doc = document
        self.name = name  #: the file name (or the name given to loads), used in messages and records

    @classmethod
    def load(cls, path, overrides=None):
        """Reads a scene file (.toml), or the resolved scene of an earlier run's record.json."""
        path = _os.fspath(path)
        scene = cls(_flexmech.load_scene(path), path)
        return scene.override(overrides)

    @classmethod
    def from_string(cls, text, name="<string>", overrides=None):
        """A scene from TOML text; `name` stands for the file in messages."""
        return cls(_flexmech.SceneDocument.parse(text, name), name).override(overrides)

    def override(self, overrides):
        """Applies overrides in place and returns the scene: {"bearing.k": 1e7,
        "bearings[1].c": 0} or a list of "path=value" strings. SceneError names the
        override if its path does not exist or its value is not TOML."""
        for a in _assignments(overrides):
            self._doc.apply_override(a)
        return self

    def copy(self):
        """An independent copy (overriding one leaves the other as it was)."""
        return Scene(self._doc.copy(), self.name)

    __copy__ = copy

    def __deepcopy__(self, memo):
        return self.copy()

    @property
    def overrides(self):
        """The overrides applied so far, as "path=value" strings."""
        return list(self._doc.overrides)

    def to_toml(self):
        """The resolved scene (file plus overrides) as TOML text, as record.json stores it."""
        return self._doc.to_toml()

    def to_dict(self):
        """The resolved scene as a dict (SI units, as in the file)."""
        return _tomllib.loads(self.to_toml())

    def check(self):
        """Builds the model once: SceneError naming file, line and key if it is invalid."""
        self._doc.check()
        return self

    def run(self, progress=None, out_dir=None):
        """Time response; see flexmech.run."""
        return run(self, progress=progress, out_dir=out_dir)

    def modes(self, speed=None, count=10, crank_angle_deg=None, out_dir=None):
        """Modes at an operating point; see flexmech.modes."""
        return modes(self, speed=speed, count=count, crank_angle_deg=crank_angle_deg, out_dir=out_dir)

    def campbell(self, speeds, count=8, orders=(1,), max_damping_ratio=0.5, out_dir=None):
        """Campbell diagram and critical speeds; see flexmech.campbell."""
        return campbell(self, speeds, count=count, orders=orders, max_damping_ratio=max_damping_ratio,
                        out_dir=out_dir)

    def sweep(self, vary, out_dir, jobs=None, resume=False):
        """A grid of runs; see flexmech.sweep."""
        return sweep(self, vary, out_dir, jobs=jobs, resume=resume)

    def __repr__(self):
        return f"Scene({self.name!r}, overrides={self.overrides!r})"


def load(path, overrides=None):
    """A scene file (or an earlier run's record.json) with optional overrides."""
    return Scene.load(path, overrides)


def loads(text, name="<string>", overrides=None):
    """A scene from TOML text."""
    return Scene.from_string(text, name, overrides)


def _scene(scene):
    return scene if isinstance(scene, Scene) else Scene.load(scene)


class RunResult:
    """The probes of a run and its record.

    result["tip_v_m"]      one column as a numpy array (time: result.time or result["time_s"])
    result.names           the columns in the CSV's order, time_s first
    result.units           column -> unit ("m", "rad", "N", "J", "W", "N m", "m/s", "rad/s", "s")
    result.data            rows x columns, exactly the numbers of run.csv
    result.record          what record.json holds (status, failure, integrator, resolved_scene, ...)
    result.statistics      the integrator's counts (steps_taken, realizations, ...)
    result.status          "completed", "interrupted" or "failed" (failure says why)
    """

    def __init__(self, raw):
        self.names = list(raw["names"])
        self.data = raw["data"]
        self.record = _json.loads(raw["record"])
        self.statistics = dict(raw["statistics"])
        self.status = raw["status"]
        self.failure = raw["failure"]
        self.rows = raw["rows"]
        self.end_time_s = raw["end_time_s"]
        self.cpu_time_s = raw["cpu_time_s"]
        self.units = {n: unit_of(n) for n in self.names}

    @property
    def time(self):
        """Output times [s]."""
        return self["time_s"]

    @property
    def probes(self):
        """Every probe column (all but time_s) as name -> array."""
        return {n: self[n] for n in self.names[1:]}

    def __getitem__(self, name):
        """One column (a view into data), in the unit units[name] gives."""
        try:
            return self.data[:, self.names.index(name)]
        except ValueError:
            raise KeyError(f"no column '{name}' (columns: {', '.join(self.names)})") from None

    def __contains__(self, name):
        """Whether the run has this column."""
        return name in self.names

    def keys(self):
        """The column names (time_s first): a RunResult reads like a dict of arrays."""
        return list(self.names)

    def __repr__(self):
        return f"RunResult(status={self.status!r}, rows={self.rows}, columns={self.names!r})"


def run(scene, progress=None, out_dir=None):
    """Runs a scene (a Scene or a path) for its [run] duration.

    progress: called as progress(time_s) after every output row, with the GIL held;
      returning False stops the run (rows kept, status "interrupted"); raising
      KeyboardInterrupt does the same; any other exception stops the run and is raised.
    out_dir: also write run.csv and record.json there, exactly as `flexmech run -o`.
    Simbody integrates with the GIL released, so runs in several threads proceed in parallel.
    A run that fails part way returns its rows with status "failed" (as the CLI, which
    exits 1); SceneError is raised before anything runs for a malformed scene."""
    s = _scene(scene)
    return RunResult(_flexmech.run(s._doc, s.name, None if out_dir is None else _os.fspath(out_dir), progress))


class Modes:
    """Modes at one operating point, sorted by damped frequency (as modes.csv).

    damped_frequency_rad_s, natural_frequency_rad_s, damping_ratio: arrays
    damped_frequency_hz: damped_frequency_rad_s / 2 pi
    whirl: "forward" | "backward" | "none" per mode; type (rotor scenes): "lateral" |
      "torsional" | "axial" | "other"; location (mechanism scenes): "rotor" | "rod"
    shapes: complex array modes x coordinates (largest entry 1); coordinates (rotor
      scenes): (shaft, node, dof) of each column, dof as in flexmech.element (Uy=1 ...)
    speed_rad_s, crank_angle_deg: the operating point used
    """

    def __init__(self, raw):
        self.__dict__.update(raw)
        self.damped_frequency_hz = self.damped_frequency_rad_s / (2 * _math.pi)

    def __len__(self):
        """The number of modes kept (at most `count`)."""
        return len(self.damped_frequency_rad_s)

    def __repr__(self):
        hz = ", ".join(f"{f:.4g}" for f in self.damped_frequency_hz)
        return f"Modes(at {self.speed_rad_s:g} rad/s: [{hz}] Hz)"


def modes(scene, speed=None, count=10, crank_angle_deg=None, out_dir=None):
    """Damped modes of a scene at `speed` [rad/s] (default: the drive's, or the crank's
    for an uncoupled mechanism) and, with a mechanism, at crank angle `crank_angle_deg`
    [deg]. The first `count` modes. out_dir: also write modes.csv and modes_record.json
    as `flexmech modes -o`."""
    s = _scene(scene)
    return Modes(_flexmech.modes(s._doc, s.name, None if speed is None else float(speed),
                                 None if crank_angle_deg is None else float(crank_angle_deg), int(count),
                                 None if out_dir is None else _os.fspath(out_dir)))


class Campbell:
    """A Campbell diagram: speeds_rad_s (n), damped_frequency_rad_s and damping_ratio
    (n x modes), whirl and type ([speed][mode] lists), critical_speeds (list of dicts:
    order, mode (1-based), speed_rad_s, frequency_rad_s, whirl, type, damping_ratio)."""

    def __init__(self, raw):
        self.__dict__.update(raw)
        self.speeds_rad_s = _np.asarray(self.speeds_rad_s)

    def long_form(self):
        """(speed, mode, frequency, whirl) arrays, one entry per speed and mode (campbell.csv's rows)."""
        n, m = self.damped_frequency_rad_s.shape
        speed = _np.repeat(self.speeds_rad_s, m)
        mode = _np.tile(_np.arange(1, m + 1), n)
        whirl = [w for row in self.whirl for w in row]
        return speed, mode, self.damped_frequency_rad_s.reshape(-1), whirl

    def __repr__(self):
        return (f"Campbell({len(self.speeds_rad_s)} speeds x {self.damped_frequency_rad_s.shape[1]} modes, "
                f"{len(self.critical_speeds)} critical speeds)")


def campbell(scene, speeds, count=8, orders=(1,), max_damping_ratio=0.5, out_dir=None):
    """Damped frequencies of the first `count` modes over `speeds` [rad/s] (increasing,
    2..10000; or "A:B:N" as --speeds), and the critical speeds where `orders` x speed
    meets a mode, leaving out modes damped above max_damping_ratio. out_dir: also write
    campbell.csv, critical_speeds.csv and campbell_record.json as `flexmech campbell -o`."""
    s = _scene(scene)
    if isinstance(speeds, str):
        spec, grid = speeds, _flexmech.parse_speeds(speeds)
    else:
        grid = [float(w) for w in speeds]
        spec = ",".join(repr(w) for w in grid)
    return Campbell(_flexmech.campbell(s._doc, s.name, grid, int(count), [float(o) for o in orders],
                                       float(max_damping_ratio), None if out_dir is None else _os.fspath(out_dir),
                                       spec))


class SweepResult:
    """A sweep's summary.csv as columns (point, the varied paths, status, cpu_time_s,
    peak_abs_<probe> ..., failure) and the directory of each point's run."""

    def __init__(self, out_dir, exit_code):
        self.out_dir = out_dir
        self.exit_code = exit_code  #: 0 if every point completed, 1 otherwise (as the CLI)
        with open(_os.path.join(out_dir, "summary.csv"), newline="") as f:
            self.rows = list(_csv.DictReader(f))
        self.columns = {}
        for name in (self.rows[0].keys() if self.rows else []):
            values = [r[name] for r in self.rows]
            try:
                self.columns[name] = _np.array([float(v) for v in values])
            except ValueError:
                self.columns[name] = values

    def __getitem__(self, name):
        """A column of summary.csv: numbers as an array, text (status, failure) as a list."""
        return self.columns[name]

    def point_dir(self, i):
        """The directory holding point i's run.csv and record.json."""
        return _os.path.join(self.out_dir, f"point_{i}")

    def run_of(self, i):
        """Point i's rows, read back from its run.csv, as a dict of arrays."""
        with open(_os.path.join(self.point_dir(i), "run.csv"), newline="") as f:
            rows = list(_csv.reader(f))
        return {name: _np.array([float(r[k]) for r in rows[1:]]) for k, name in enumerate(rows[0])}


def sweep(scene, vary, out_dir, jobs=None, resume=False):
    """`flexmech sweep` from Python: vary is {"bearing.k": [1e6, 1e7], ...} (several
    paths make a grid) or a list of "path=v1,v2" strings. Points run in parallel on
    `jobs` threads (default: the machine's cores), each into out_dir/point_N; returns
    the SweepResult of out_dir/summary.csv. A point whose scene is refused fails alone.
    Ctrl-C starts no new point and ends the running ones at their next row (rows and
    records kept, status "interrupted"; points not started are "missing"); exit_code is 1."""
    s = _scene(scene)
    if isinstance(vary, dict):
        vary = [f"{k}=" + ",".join(_toml_value(v) for v in values) for k, values in vary.items()]
    jobs = jobs or (_os.cpu_count() or 1)
    out_dir = _os.fspath(out_dir)
    code = _flexmech.sweep(s._doc, s.name, list(vary), int(jobs), bool(resume), out_dir)
    return SweepResult(out_dir, code)


from . import plots  # noqa: E402  (matplotlib is imported by the plot functions only)
