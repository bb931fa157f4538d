#!/usr/bin/python3
"""Issue 17's analyses through the commands the README shows: `flexmech static`
(bearing reactions against the statics, the deflection at the load against the beam's
closed form), `flexmech response --force` (an FRF against the Jeffcott rotor's
receptance, and reciprocity), the log decrement in `modes` and `campbell` with the
stability map, and the plots (mode shapes with their whirl as `modes` labels it, a time
run's orbit, the stability map, the GIF's end view and its elastic-only magnification).

   test_flexmech_analyses.py FLEXMECH_EXE EXAMPLE_SCENES_DIR"""
import cmath
import csv
import importlib.util
import json
import math
import os
import subprocess
import sys
import tempfile

from flexmech_cli_testing import Checks, rows

EXE, SCENES = sys.argv[1], sys.argv[2]
HERE = os.path.dirname(os.path.abspath(__file__))
TESTS = os.path.join(HERE, "scenes")
PLOT = os.path.join(HERE, "..", "examples", "flexmech_plot.py")
checks = Checks(EXE)
check, run = checks.check, checks.run
E, G, RHO, KAPPA = 207e9, 79.5e9, 7800, 0.886
PNG = b"\x89PNG\r\n\x1a\n"


def plot(*args):
    r = subprocess.run([sys.executable, PLOT, *args], capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


def is_png(path):
    return os.path.exists(path) and open(path, "rb").read(8) == PNG and os.path.getsize(path) > 5000


def table(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


with tempfile.TemporaryDirectory() as d:
    # --- flexmech static: a point load P at a on a shaft on two bearings.
    out = os.path.join(d, "static")
    code, text = run("static", os.path.join(TESTS, "static_point_load.toml"), "-o", out)
    check(code == 0, f"static exits 0 ({text.strip()[-160:]})")
    L, a, r, kb = 1.0, 0.3, 0.02, 1e9
    b = L - a
    P = (-1000.0, 400.0)
    A, I = math.pi * r * r, math.pi * r ** 4 / 4
    reactions = table(os.path.join(out, "bearing_reactions.csv"))
    R1 = [float(reactions[0]["reaction_y_N"]), float(reactions[0]["reaction_z_N"])]
    R2 = [float(reactions[1]["reaction_y_N"]), float(reactions[1]["reaction_z_N"])]
    check(all(abs(R1[k] + P[k] * b / L) < 1e-6 * 1000 and abs(R2[k] + P[k] * a / L) < 1e-6 * 1000 for k in (0, 1)),
          f"static: R1 = -P b/L, R2 = -P a/L (got {R1}, {R2})")
    record = json.load(open(os.path.join(out, "static_record.json")))
    check(abs(record["lateral_balance_N"][0]) < 1e-6 * 1000 and abs(record["lateral_balance_N"][1]) < 1e-6 * 1000,
          f"static_record.json: reactions balance the applied load ({record['lateral_balance_N']})")
    at_load = [row for row in table(os.path.join(out, "static.csv")) if abs(float(row["station_m"]) - a) < 1e-9][0]
    worst = 0
    for k, col in enumerate(("uy_m", "uz_m")):
        d1, d2 = -R1[k] / kb, -R2[k] / kb
        ref = P[k] * a * a * b * b / (3 * E * I * L) + P[k] * a * b / (KAPPA * G * A * L) + (d1 * b + d2 * a) / L
        worst = max(worst, abs(float(at_load[col]) / ref - 1))
    check(worst < 1e-3, f"static: deflection at the load = P a^2 b^2/(3EIL) + shear + bearings ({worst * 100:.4f} %)")
    # With gravity: the reactions carry the weight as well.
    out = os.path.join(d, "static_g")
    code, text = run("static", os.path.join(TESTS, "static_point_load.toml"), "-o", out, "--set",
                     "gravity.g=[0.0, -9.81, 0.0]")
    weight = RHO * A * L * 9.81
    reactions = table(os.path.join(out, "bearing_reactions.csv")) if code == 0 else []
    total = sum(float(x["reaction_y_N"]) for x in reactions)
    check(code == 0 and abs(total - (weight - P[0])) < 1e-6 * weight,
          f"static with gravity: the reactions carry weight + load ({total} N, {weight - P[0]} N)")
    # The same shaft along the oblique axis (1, 1, 1)/sqrt(3): the reactions (in the shaft
    # frame's y, z) carry the applied load's component normal to the axis, g_n = F - (F . a) a.
    out = os.path.join(d, "static_oblique")
    code, text = run("static", os.path.join(TESTS, "static_point_load.toml"), "-o", out, "--set",
                     "gravity.g=[0.0, -9.81, 0.0]", "--set", "shafts[0].axis=[1.0, 1.0, 1.0]")
    reactions = table(os.path.join(out, "bearing_reactions.csv")) if code == 0 else []
    total = [sum(float(x[f"reaction_{c}_N"]) for x in reactions) for c in ("y", "z")]
    F = (0.0, P[0] - weight, P[1])
    along = sum(F) / 3
    normal = math.sqrt(sum((f - along) ** 2 for f in F))
    record = json.load(open(os.path.join(out, "static_record.json"))) if code == 0 else {}
    balance = record.get("lateral_balance_N") or [1e9, 1e9]
    check(code == 0 and abs(math.hypot(*total) - normal) < 1e-6 * weight and max(map(abs, balance)) < 1e-6 * weight,
          f"static, oblique shaft: the reactions carry the load normal to the axis ({math.hypot(*total)} N, "
          f"{normal} N; balance {balance}) ({text.strip()[-160:]})")
    code, text = run("static", os.path.join(SCENES, "paper_coupled.toml"), "-o", os.path.join(d, "no"))
    check(code == 2 and "mechanism" in text and not os.path.exists(os.path.join(d, "no")),
          "static on a mechanism scene exits 2, naming the mechanism, and writes nothing")

    # --- flexmech response --force: the Jeffcott rotor's receptance at its disk, at rest.
    jeffcott = os.path.join(TESTS, "jeffcott_unbalance.toml")
    out = os.path.join(d, "frf")
    code, text = run("response", jeffcott, "--force", "rotor:0.25:uy", "--frequencies", "0:400:201", "--shaft",
                     "rotor", "--station", "0.25", "--speed", "0", "-o", out)
    check(code == 0, f"response --force exits 0 ({text.strip()[-160:]})")
    r, L, kb, cb, cd, mdisk = 0.01, 0.5, 1e8, 800, 1400, 20
    A, I = math.pi * r * r, math.pi * r ** 4 / 4
    M = mdisk + 17 / 35 * RHO * A * L
    flex = L ** 3 / (48 * E * I) + L / (4 * KAPPA * G * A)
    worst_amp = worst_phase = 0
    frf = table(os.path.join(out, "frf.csv"))
    for row in frf:
        w = float(row["frequency_rad_s"])
        H = 1 / (1 / (flex + 1 / (2 * (kb + 1j * w * cb))) - M * w * w + 1j * w * cd)
        worst_amp = max(worst_amp, abs(float(row["amplitude"]) / abs(H) - 1))
        worst_phase = max(worst_phase, abs((float(row["phase_deg"]) - math.degrees(cmath.phase(H)) + 180) % 360 - 180))
    check(len(frf) == 201 and worst_amp < 2e-3 and worst_phase < 0.2,
          f"frf.csv: receptance = 1/(k - M w^2 + i c w) (worst {worst_amp * 100:.3f} %, {worst_phase:.3f} deg)")
    rec = json.load(open(os.path.join(out, "frf_record.json")))
    check(rec["amplitude_unit"] == "m/N" and rec["input"]["dof"] == "uy", "frf_record.json: input, output, units")
    # Reciprocity: force at 0.125 m, probe at 0.375 m, and the other way round.
    h = []
    for force, station in (("rotor:0.125:uy", "0.375"), ("rotor:0.375:uy", "0.125")):
        o = os.path.join(d, "frf_" + station)
        code, _ = run("response", jeffcott, "--force", force, "--frequencies", "50:500:10", "--shaft", "rotor",
                      "--station", station, "--speed", "0", "-o", o)
        h.append([complex(float(x["real"]), float(x["imag"])) for x in table(os.path.join(o, "frf.csv"))])
    check(all(abs(x - y) <= 1e-8 * abs(x) for x, y in zip(*h)), "response --force: H_ij = H_ji at rest")
    code, text = run("response", jeffcott, "--force", "rotor:0.25:uy", "--speeds", "0:10:3", "--shaft", "rotor",
                     "--station", "0.25", "-o", os.path.join(d, "no"))
    check(code == 2 and "--speeds" in text and not os.path.exists(os.path.join(d, "no")),
          "--force with --speeds exits 2 and writes nothing")
    code, text = run("response", jeffcott, "--force", "rotor:0.2:uy", "--frequencies", "0:10:3", "--shaft", "rotor",
                     "--station", "0.25", "-o", os.path.join(d, "no"))
    check(code == 2 and "'--force'" in text and "not a node" in text, "--force between nodes exits 2 naming --force")
    code, text = run("response", jeffcott, "--force", "rotor:0.25:ux", "--frequencies", "0:10:3", "--shaft", "rotor",
                     "--station", "0.25", "-o", os.path.join(d, "no"))
    check(code == 2 and "no free coordinate ux" in text, "--force on a dof the node lacks exits 2")
    code, text = run("response", jeffcott, "--force", "rotor:0.25:uy", "--frequencies", "10:0:3", "--shaft", "rotor",
                     "--station", "0.25", "-o", os.path.join(d, "no"))
    check(code == 2 and "'--frequencies'" in text, "bad --frequencies exits 2")

    # --- modes: log decrement and mode shapes; the mode-shape plot's whirl as modes labels it.
    out = os.path.join(d, "modes")
    code, text = run("modes", jeffcott, "--speed", "300", "--count", "6", "-o", out)
    modes = table(os.path.join(out, "modes.csv"))
    ok = code == 0 and all(
        abs(float(m["log_decrement"]) - 2 * math.pi * float(m["damping_ratio"]) / math.sqrt(1 - float(m["damping_ratio"]) ** 2))
        <= 1e-8 * max(1, abs(float(m["log_decrement"]))) for m in modes)
    check(ok, "modes.csv: log_decrement = 2 pi zeta / sqrt(1 - zeta^2)")
    seen = set()
    for m in modes:
        if m["whirl"] not in ("forward", "backward") or m["whirl"] in seen:
            continue
        seen.add(m["whirl"])
        png = os.path.join(d, f"mode_{m['mode']}.png")
        code, text = plot("mode-shape", png, os.path.join(out, "mode_shapes.csv"), "--mode", m["mode"], "--modes",
                          os.path.join(out, "modes.csv"))
        check(code == 0 and is_png(png) and f": {m['whirl']} whirl" in text,
              f"mode-shape plot of mode {m['mode']} finds {m['whirl']} whirl as modes.csv says ({text.strip()})")
    check(seen == {"forward", "backward"}, "a forward and a backward mode plotted")

    # --- campbell: log decrement and the stability map of the cross-coupled rotor.
    out = os.path.join(d, "campbell")
    code, text = run("campbell", os.path.join(TESTS, "cross_coupled_jeffcott.toml"), "--speeds", "0:600:7", "--count",
                     "4", "-o", out)
    check(code == 0, f"campbell exits 0 ({text.strip()[-120:]})")
    cb = table(os.path.join(out, "campbell.csv"))
    smap = table(os.path.join(out, "stability_map.csv"))
    consistent = len(smap) == 7 and all(
        abs(float(smap[int(i // 4)][f"log_decrement_{row['mode']}"]) - float(row["log_decrement"])) <= 1e-9 * (1 + abs(float(row["log_decrement"])))
        for i, row in enumerate(cb))
    check(consistent, "stability_map.csv holds campbell.csv's log decrements, one row per speed")
    forward_unstable = all(float(row["log_decrement"]) < 0 for row in cb if row["whirl"] == "forward" and
                           float(row["damped_frequency_rad_s"]) < 300)
    check(forward_unstable, "the cross-coupled forward mode has a negative log decrement (q > c_d w_n)")
    rec = json.load(open(os.path.join(out, "campbell_record.json")))
    check(rec["least_log_decrement"] < 0, f"campbell_record.json: least log decrement {rec['least_log_decrement']}")
    png = os.path.join(d, "stability.png")
    code, text = plot("stability", png, os.path.join(out, "stability_map.csv"))
    check(code == 0 and is_png(png) and "unstable: mode" in text, f"stability plot ({text.strip()})")
    out = os.path.join(d, "campbell_stable")
    code, _ = run("campbell", jeffcott, "--speeds", "0:600:4", "--count", "4", "-o", out)
    code, text = plot("stability", os.path.join(d, "stable.png"), os.path.join(out, "stability_map.csv"))
    check(code == 0 and "stable: no log decrement below zero" in text,
          f"the damped Jeffcott rotor is stable, its undamped torsional mode neutral ({text.strip()})")
    rec = json.load(open(os.path.join(out, "campbell_record.json")))
    check(rec["stability_thresholds"] == [], "no stability threshold from the undamped mode's rounding")

    # --- orbit from a time run: the unbalance drives a forward whirl.
    out = os.path.join(d, "orbit_run")
    code, text = run("run", jeffcott, "-o", out, "--set", "run.duration=0.2", "--set", "integrator.accuracy=1e-6")
    header = rows(os.path.join(out, "run.csv"))[0] if code == 0 else []
    uy = [c for c in header if c.endswith("_uy_m")]
    uz = [c for c in header if c.endswith("_uz_m")]
    png = os.path.join(d, "orbit.png")
    code, text = plot("orbit", png, os.path.join(out, "run.csv"), "--y", uy[0] if uy else "?", "--z",
                      uz[0] if uz else "?", "--skip", "0.1")
    check(code == 0 and is_png(png) and "forward whirl" in text, f"orbit of the unbalanced disk is forward ({text.strip()})")

    # --- the GIF: end view (y-z) and the elastic-only magnification on the coupled scene.
    out = os.path.join(d, "coupled")
    code, text = run("run", os.path.join(SCENES, "paper_coupled.toml"), "-o", out, "--vtk", "--set",
                     "run.duration=0.02", "--set", "run.output_interval=2e-3")
    check(code == 0, f"coupled run --vtk exits 0 ({text.strip()[-120:]})")
    spec = importlib.util.spec_from_file_location("flexmech_plot", PLOT)
    fp = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(fp)
    check(any(h == 1 and v == 2 for _, h, v in fp.VIEWS), "the GIF has a y-z view")
    frames = sorted(f for f in os.listdir(os.path.join(out, "vtk")) if f.endswith(".vtp"))
    points, disp, lines = fp.read_vtp(os.path.join(out, "vtk", frames[-1]))
    rod = lines[2]  # the two shafts, then the rod, then the crank (SceneModel::getPolylines)
    F = 200.0
    drawn = fp.drawn_points(points, disp, F)[rod]
    length = math.dist(drawn[0], drawn[-1])
    bound = F * (math.hypot(*disp[rod[0]]) + math.hypot(*disp[rod[-1]]))
    first, _, _ = fp.read_vtp(os.path.join(out, "vtk", frames[0]))
    old = (first + F * (points - first))[rod]
    check(abs(length - 1.0) <= bound + 1e-9 and abs(math.dist(old[0], old[-1]) - 1.0) > 0.1,
          f"GIF at x200: the 1 m rod drawn {length:.4f} m (bound 1 +- {bound:.4f} m; magnifying the rocking: "
          f"{math.dist(old[0], old[-1]):.3f} m)")
    gif = os.path.join(d, "coupled.gif")
    args = type("A", (), {"out": gif, "pvd": os.path.join(out, "vtk", "frame.pvd"), "magnify": F, "fps": 5})
    fig = fp.animate(args)
    labels = [(ax.get_xlabel(), ax.get_ylabel()) for ax in fig.axes]
    check(("y [m]", "z [m]") in labels and open(gif, "rb").read(6) in (b"GIF89a", b"GIF87a"),
          f"animate draws the y-z view into a GIF ({labels})")

sys.exit(checks.finish())
