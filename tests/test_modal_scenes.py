#!/usr/bin/python3
"""The modal scenes (issue 13) against the node-body model, through the flexmech
command, on a reduced window (the full study is validation/work_precision/
modal_trade.py):

- uncoupled, 0.02 s: the modal rod (2, 4, 8 modes) against the node model refined
  to 16 elements at accuracy 1e-7; the error of tip v (max over the window,
  relative to the peak) and of its RMS must shrink as modes are added, and with 8
  modes lie within 2 % (the node model's own lumped-mass mesh error at 16
  elements is about 1 %: reports/work_precision);
- coupled, 0.05 s: the modal scene against the node scene at its default, tip v
  peak within 1 % and RMS within 1 %, a VTK frame written, and the modal run
  cheaper than the node run.
usage: test_modal_scenes.py FLEXMECH SCENE_DIR
"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile


def run(flexmech, scene, out, *overrides, extra=()):
    cmd = [flexmech, "run", scene, "-o", out, *extra]
    for o in overrides:
        cmd += ["--set", o]
    p = subprocess.run(cmd, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    rows = list(csv.DictReader(open(os.path.join(out, "run.csv"))))
    return [float(r["tip_v_m"]) for r in rows], json.load(open(os.path.join(out, "record.json")))


def errors(v, ref):
    n = min(len(v), len(ref))
    peak = max(abs(x) for x in ref[:n])
    e = max(abs(a - b) for a, b in zip(v[:n], ref[:n])) / peak
    rms = math.sqrt(sum(x * x for x in v[:n]) / n) / math.sqrt(sum(x * x for x in ref[:n]) / n) - 1
    return e, abs(rms)


def main(argv):
    flexmech, scenes = argv[1], argv[2]
    work = tempfile.mkdtemp(prefix="modal_scenes_")
    unc_modal = os.path.join(scenes, "paper_uncoupled_modal.toml")
    unc_nodes = os.path.join(scenes, "paper_uncoupled.toml")
    ref, _ = run(flexmech, unc_nodes, os.path.join(work, "nodes16"), "run.duration=0.02", "mechanism.rod.elements=16",
                 "integrator.accuracy=1e-7")
    previous = None
    for modes in (2, 4, 8):
        v, _ = run(flexmech, unc_modal, os.path.join(work, f"modal{modes}"), "run.duration=0.02",
                   f"mechanism.rod.modes={modes}")
        e, rms = errors(v, ref)
        print(f"uncoupled, {modes} rod modes: e = {e:.3g}, RMS {rms:.3g}")
        if previous:
            assert e < previous[0] and rms < previous[1], (modes, e, rms, previous)
        previous = (e, rms)
    assert previous[0] < 0.02, previous

    cpl_modal = os.path.join(scenes, "paper_coupled_modal.toml")
    cpl_nodes = os.path.join(scenes, "paper_coupled.toml")
    ref, rec_nodes = run(flexmech, cpl_nodes, os.path.join(work, "coupled_nodes"), "run.duration=0.05")
    v, rec_modal = run(flexmech, cpl_modal, os.path.join(work, "coupled_modal"), "run.duration=0.05",
                       "run.output_interval=1e-4", extra=["--vtk"])
    peak, peak_ref = max(abs(x) for x in v), max(abs(x) for x in ref)
    _, rms = errors(v, ref)
    print(f"coupled: peak {peak:.5g} against {peak_ref:.5g} m, RMS {rms:.3g}; CPU {rec_modal['cpu_time_s']:.2f} s "
          f"against {rec_nodes['cpu_time_s']:.2f} s")
    assert abs(peak / peak_ref - 1) < 0.01 and rms < 0.01, (peak, peak_ref, rms)
    assert rec_modal["cpu_time_s"] < rec_nodes["cpu_time_s"], (rec_modal["cpu_time_s"], rec_nodes["cpu_time_s"])
    assert os.path.exists(os.path.join(work, "coupled_modal", "vtk", "frame.pvd"))

    # `modes` on the coupled modal scene: the reduced model's own linearization,
    # whirl read through the carriers. The node scene's 6 lumped rod elements
    # differ by discretisation (about 1 % here), so the check is 2 % and equal
    # labels over the first six modes.
    def modes(scene, name):
        out = os.path.join(work, name)
        p = subprocess.run([flexmech, "modes", scene, "-o", out, "--count", "6"], capture_output=True, text=True)
        assert p.returncode == 0, p.stderr
        return list(csv.DictReader(open(os.path.join(out, "modes.csv"))))
    m_modal, m_nodes = modes(cpl_modal, "modes_modal"), modes(cpl_nodes, "modes_nodes")
    assert len(m_modal) == len(m_nodes) == 6, (len(m_modal), len(m_nodes))
    for a, b in zip(m_modal, m_nodes):
        fa, fb = float(a["damped_frequency_hz"]), float(b["damped_frequency_hz"])
        print(f"mode {a['mode']}: modal {fa:.4g} Hz {a['whirl']} {a['location']}, nodes {fb:.4g} Hz {b['whirl']} {b['location']}")
        assert abs(fa / fb - 1) < 0.02, (a, b)
        assert (a["whirl"], a["location"]) == (b["whirl"], b["location"]), (a, b)
    print("1 passed, 0 failed")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
