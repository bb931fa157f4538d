"""Runs the study's unique configurations as `flexmech sweep`s.

Each unique configuration belongs to one sweep: (scene, fixed overrides, one
varied path). A figure's own sweep takes its new points first; a configuration
already run for an earlier figure is not run again. The sweeps run `jobs` at a
time, each with --jobs 1, longest first, so that short sweeps fill the cores
while long ones run; --resume skips points whose records are complete.
"""
import concurrent.futures
import csv
import hashlib
import json
import os
import re
import subprocess
import time

from study_configs import SCENES


def _slug(text):
    """A directory name for a sweep; long ones are cut and made unique by a hash."""
    slug = re.sub(r"[^A-Za-z0-9.=-]+", "_", text).strip("_")
    if len(slug) <= 90:
        return slug
    return slug[:80] + "_" + hashlib.sha1(text.encode()).hexdigest()[:8]


class Sweep:
    def __init__(self, scene, fixed, path):
        self.scene, self.fixed, self.path = scene, tuple(fixed), path
        self.values = []
        self.configs = []

    def name(self):
        return _slug("_".join([self.scene, *self.fixed, self.path]))

    def add(self, config, value):
        self.configs.append(config)
        self.values.append(value)


def plan_sweeps(figs):
    """Assigns every unique configuration to one sweep; returns the sweeps in order."""
    sweeps = {}
    assigned = {}

    def put(key, config, value):
        if key not in sweeps:
            sweeps[key] = Sweep(*key)
        sweeps[key].add(config, value)
        assigned[config] = sweeps[key]

    for f in figs:
        if not f.sweep:
            continue
        scene, fixed, path = f.sweep
        for c in f.curves:
            if c.config in assigned or c.config.scene != scene:
                continue
            rest = [o for o in c.config.overrides if not o.startswith(path + "=")]
            if sorted(rest) != sorted(o for o in fixed if o in c.config.overrides):
                continue  # not a point of this sweep (e.g. the uncoupled curve of Fig. 11)
            value = next((o.partition("=")[2] for o in c.config.overrides if o.startswith(path + "=")), None)
            if value is None:
                continue  # the scene's own value: left to the generic rule below
            put((scene, tuple(rest), path), c.config, value)
    for f in figs:
        for c in f.curves:
            if c.config in assigned:
                continue
            if c.config.overrides:
                *rest, last = c.config.overrides
                path, _, value = last.partition("=")
                put((c.config.scene, tuple(rest), path), c.config, value)
            else:  # the scene itself: a one-point sweep over its own duration
                put((c.config.scene, (), "run.duration"), c.config, None)
    return list(sweeps.values()), assigned


def run_sweeps(flexmech, sweeps, work, duration, jobs, log):
    """Runs every sweep; returns {config: point directory} and the wall time."""
    os.makedirs(work, exist_ok=True)

    def command(s):
        values = [v if v is not None else repr(duration) for v in s.values]
        cmd = [flexmech, "sweep", SCENES[s.scene], "--set", f"run.duration={duration!r}"]
        for o in s.fixed:
            cmd += ["--set", o]
        cmd += ["--vary", f"{s.path}={','.join(values)}", "--jobs", "1", "--resume", "-o", os.path.join(work, s.name())]
        return cmd

    def run(s):
        cmd = command(s)
        with open(os.path.join(work, s.name() + ".log"), "w") as out:
            rc = subprocess.run(cmd, stdout=out, stderr=subprocess.STDOUT).returncode
        log(f"  sweep {s.name()} ({len(s.values)} points): exit {rc}")
        return rc

    # Longest first: coupled points cost about 2.5 times an uncoupled one.
    order = sorted(sweeps, key=lambda s: -len(s.values) * (2.5 if s.scene == "coupled" else 1.0))
    start = time.time()
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        codes = list(pool.map(run, order))
    wall = time.time() - start
    dirs = {}
    for s in sweeps:
        for i, c in enumerate(s.configs):
            dirs[c] = os.path.join(work, s.name(), f"point_{i}")
    return dirs, wall, codes


def load_run(point_dir):
    """(record, columns) of one point: columns maps each CSV header to a list of floats."""
    with open(os.path.join(point_dir, "record.json")) as f:
        record = json.load(f)
    columns = {}
    path = os.path.join(point_dir, "run.csv")
    if os.path.exists(path):
        with open(path, newline="") as f:
            reader = csv.reader(f)
            header = next(reader)
            data = [[float(x) for x in row] for row in reader]
        for k, name in enumerate(header):
            columns[name] = [row[k] for row in data]
    return record, columns
