#!/usr/bin/python3
"""The README's tutorial in Python, step for step beside the C++ ("Using the library
from C++" and "The flexmech command"):

  1. the element layer: a steel shaft of Timoshenko elements, its undamped modes,
     then spinning with whirl labels (the README's C++ snippet);
  2. a scene file: load, override, inspect the resolved scene;
  3. its modes and a Campbell diagram with critical speeds;
  4. a time response with a progress callback, and its plots.

    PYTHONPATH=build/python python3 examples/python/tutorial.py [--duration 0.02] [--out DIR]
"""
import argparse
import os

import numpy as np

import flexmech
from flexmech import element as el

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "..", "scenes", "paper_geared_rotor.toml")


def step1_element_layer():
    # C++: Material::fromModuli(207e9, 79.5e9, 7800, "steel"), BeamModel::uniform(0.5, 16, p) ...
    steel = el.Material.from_moduli(207e9, 79.5e9, 7800, "steel")
    p = el.BeamProperties.from_material(steel, el.CrossSection.solid_circle(0.0185))
    shaft = el.BeamModel.uniform(0.5, 16, p)
    shaft.set_carried_dofs([el.Uy, el.Rz])  # in-plane bending
    shaft.fix(0, [el.Uy])
    shaft.fix(16, [el.Uy])
    s = shaft.assemble("consistent")
    omega, _ = el.undamped_modes(s.M, s.K)
    print("1. pinned-pinned shaft, first three bending frequencies [rad/s]:", np.round(omega[:3], 1))
    # Spinning at 1000 rad/s: both bending planes, gyroscopic coupling, whirl labels.
    shaft.set_carried_dofs([el.Uy, el.Uz, el.Ry, el.Rz])
    shaft.fix(0, [el.Uz])
    shaft.fix(16, [el.Uz])
    for m in el.spinning_modes(shaft.assemble("rigid-half-elements"), 1000.0)[:4]:
        print(f"   {m.damped_frequency:9.1f} rad/s {m.whirl}")


def step2_scene(duration):
    # CLI: flexmech run SCENE --set bearing.k=1e7
    scene = flexmech.load(SCENE, {"bearing.k": 1e7, "run.duration": duration})
    resolved = scene.to_dict()
    print(f"2. scene {resolved['scene']['name']!r}: {len(resolved['shafts'])} shafts, "
          f"bearing k = {resolved['bearing']['k']:g} N/m, overrides {scene.overrides}")
    try:
        scene.copy().override({"bearing.k": -1.0}).check()
    except flexmech.SceneError as e:  # the CLI's message: file, line, key, and the override
        print(f"   a bad override is refused: {e}")
    return scene


def step3_modes(scene, out):
    # CLI: flexmech modes SCENE --count 8; flexmech campbell SCENE --speeds 0:2000:21 --orders 1,28
    modes = scene.modes(count=8)
    print(f"3. modes at {modes.speed_rad_s:g} rad/s:")
    for f, z, w, t in zip(modes.damped_frequency_hz, modes.damping_ratio, modes.whirl, modes.type):
        print(f"   {f:10.2f} Hz  zeta {z:.4f}  {w:8s} {t}")
    diagram = scene.campbell("0:2000:11", count=6, orders=(1, 28))
    for c in diagram.critical_speeds[:5]:
        print(f"   critical speed: order {c['order']:g} meets mode {c['mode']} at {c['speed_rad_s']:.1f} rad/s")
    flexmech.plots.campbell(diagram, orders=(1, 28), out=os.path.join(out, "campbell.png"))
    flexmech.plots.mode_shapes(modes, out=os.path.join(out, "mode_shapes.png"))


def step4_run(scene, out):
    # CLI: flexmech run SCENE -o DIR (run.csv, record.json)
    rows = []
    result = scene.run(progress=lambda t: rows.append(t) is None, out_dir=os.path.join(out, "run"))
    print(f"4. run: {result.status}, {result.rows} rows, {result.statistics['steps_taken']} steps; "
          f"progress called {len(rows)} times; columns {result.names[1:]}")
    flexmech.plots.timeseries(result, ["driven_n5_uy_m", "mesh0_force_N"], out=os.path.join(out, "timeseries.png"))
    flexmech.plots.spectrum(result, "driven_n5_uy_m", out=os.path.join(out, "spectrum.png"))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--duration", type=float, default=0.02, help="simulated time of step 4 [s]")
    parser.add_argument("--out", default="results/python_tutorial")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    import matplotlib

    matplotlib.use("Agg")
    step1_element_layer()
    scene = step2_scene(args.duration)
    step3_modes(scene, args.out)
    step4_run(scene, args.out)
    print(f"plots in {args.out}/")


if __name__ == "__main__":
    main()
