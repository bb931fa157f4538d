#!/usr/bin/python3
"""The tutorial cannot rot (issue 16): run by ctest as Tutorial.CodeBlocksAreSourcesAndProgramsRun.

  check_tutorial.py SOURCE_DIR BUILD_DIR [--chapters 1,2,3,4,5] [--keep DIR]

1. Every fenced code block of examples/tutorial/*.md is preceded by a marker line
   <!-- file: PATH -->, <!-- file: PATH#REGION --> or <!-- file: PATH@FIRST..END -->
   and is byte-identical to that file, to the lines between "[tutorial:REGION]" and
   "[/tutorial:REGION]" in it (marker lines excluded), or to the lines from the first
   one that starts with FIRST up to the next one that starts with END (excluded; for
   files the tutorial shows but does not own, e.g. the scenes). A block without a
   marker, a missing file, region or anchor, or a difference fails, and so does an
   indented (unmarked) code block.
2. Every figure a chapter shows (![...](figures/NAME.png)) is committed, and every
   committed figure is shown.
3. examples/tutorial/tutorial.sh runs every chapter's commands, the ones the chapters
   show, with short runs (QUICK="--set run.duration=0.03"; the text states the full
   run) and figures written to a scratch directory: each figure a chapter shows must
   come out of them.
4. The physics each chapter states is asserted on those outputs, against closed
   forms and independent computations written here (not the library's).

Chapters run in the order given; chapter 4 also reads chapter 3's uncoupled run.
"""
import csv
import glob
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

QUICK_DURATION = 0.03  # s, every time run of the test (the chapters say what the full run is)


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def check(cond, msg):
    if not cond:
        fail(msg)
    print("  ok: " + msg)


# --------------------------------------------------------------------------- 1, 2
def anchored_text(path, first, end):
    lines = open(path).read().split("\n")
    start = next((i for i, l in enumerate(lines) if l.startswith(first)), None)
    if start is None:
        fail(f"{path}: no line starts with '{first}'")
    stop = next((i for i in range(start + 1, len(lines)) if lines[i].startswith(end)), None)
    if stop is None:
        fail(f"{path}: no line after '{first}' starts with '{end}'")
    return "\n".join(lines[start:stop]) + "\n"


def region_text(path, region):
    lines = open(path).read().split("\n")
    if region is None:
        return "\n".join(lines).rstrip("\n") + "\n"
    start = [i for i, l in enumerate(lines) if l.strip().endswith(f"[tutorial:{region}]")]
    end = [i for i, l in enumerate(lines) if l.strip().endswith(f"[/tutorial:{region}]")]
    if len(start) != 1 or len(end) != 1 or end[0] <= start[0]:
        fail(f"{path}: region '{region}' not found exactly once")
    return "\n".join(lines[start[0] + 1:end[0]]) + "\n"


def check_code_blocks(source, chapters):
    marker = re.compile(r"^<!-- file: (\S+?)(?:#(\S+)|@(.+?)\.\.(.+?))? -->$")
    blocks = 0
    for md in chapters:
        in_chapter = blocks
        lines = open(md).read().split("\n")
        i = 0
        while i < len(lines):
            if lines[i].startswith("    ") and (i == 0 or not lines[i - 1].strip()):
                fail(f"{md}:{i + 1}: an indented code block (equations go in '> ' quotes, code in marked fences)")
            if lines[i].startswith("```"):
                m = marker.match(lines[i - 1]) if i > 0 else None
                if not m:
                    fail(f"{md}:{i + 1}: a code block without a <!-- file: PATH#REGION --> marker line")
                j = i + 1
                while j < len(lines) and not lines[j].startswith("```"):
                    j += 1
                if j == len(lines):
                    fail(f"{md}:{i + 1}: unclosed code block")
                shown = "\n".join(lines[i + 1:j]) + "\n"
                path = os.path.join(source, m.group(1))
                if not os.path.isfile(path):
                    fail(f"{md}:{i}: {m.group(1)} does not exist")
                expected = (anchored_text(path, m.group(3), m.group(4)) if m.group(3) else
                            region_text(path, m.group(2)))
                if shown != expected:
                    import difflib
                    diff = "".join(difflib.unified_diff(expected.splitlines(True), shown.splitlines(True),
                                                        m.group(0), md))
                    fail(f"{md}:{i + 1}: the block differs from {m.group(1)}#{m.group(2)}:\n{diff}")
                blocks += 1
                i = j + 1
            else:
                i += 1
        if os.path.basename(md)[:2].isdigit() and blocks == in_chapter:
            fail(f"{md}: a chapter without a code block")
    check(blocks > 0, f"{blocks} code blocks, each identical to its source file or region")


def shown_figures(chapters):
    figs = set()
    for md in chapters:
        figs |= set(re.findall(r"!\[[^\]]*\]\(figures/([^)]+\.png)\)", open(md).read()))
    return figs


# --------------------------------------------------------------------------- helpers
def read_csv(path):
    rows = list(csv.DictReader(open(path)))
    out = {}
    for k in rows[0]:
        try:
            out[k] = [float(r[k]) for r in rows]
        except ValueError:
            out[k] = [r[k] for r in rows]
    return out, rows


def rel_max_diff(a, b):
    n = min(len(a), len(b))
    peak = max(abs(x) for x in b[:n])
    return max(abs(x - y) for x, y in zip(a[:n], b[:n])) / peak


# --------------------------------------------------------------------------- chapter 1
def closed_forms(L, n):
    """Simply supported shaft of chapter 1 (r = 18.5 mm steel), in Hz: EB, Rayleigh, Timoshenko."""
    E, G, rho, r, kappa = 207e9, 79.5e9, 7800.0, 0.0185, 0.886
    A, I = math.pi * r * r, math.pi * r ** 4 / 4
    EI, kGA, rhoA, rhoI = E * I, kappa * G * A, rho * A, rho * I
    k = n * math.pi / L
    eb = math.sqrt(EI * k ** 4 / rhoA)
    ray = math.sqrt(EI * k ** 4 / (rhoA + rhoI * k * k))
    a, b, c = rhoA * rhoI / kGA, rhoA + rhoI * k * k + rhoA * EI * k * k / kGA, EI * k ** 4
    timo = math.sqrt((b - math.sqrt(b * b - 4 * a * c)) / (2 * a))
    return [w / (2 * math.pi) for w in (eb, ray, timo)]


def chapter1(out):
    _, rows = read_csv(os.path.join(out, "ch1", "frequencies.csv"))
    get = lambda L, ne, n: next(r for r in rows if float(r["length_m"]) == L and int(r["elements"]) == ne
                                and int(r["mode"]) == n)
    worst = 0
    for r in rows:
        ref = closed_forms(float(r["length_m"]), int(r["mode"]))
        for value, name in zip(ref, ("euler_bernoulli_hz", "rayleigh_hz", "timoshenko_hz")):
            worst = max(worst, abs(float(r[name]) / value - 1))
    check(worst < 1e-10, f"the program's closed forms equal an independent evaluation ({worst:.1e})")
    fe32 = max(abs(float(get(L, 32, n)["fe_timoshenko_hz"]) / closed_forms(L, n)[2] - 1)
               for L in (0.254, 1.0) for n in (1, 2, 3, 4))
    check(fe32 < 2.5e-3, f"32 Timoshenko elements within 0.25 % of Timoshenko theory, modes 1-4 ({fe32:.2e})")
    ratio = closed_forms(0.254, 1)[2] / closed_forms(0.254, 1)[0]
    ratio4 = closed_forms(0.254, 4)[2] / closed_forms(0.254, 4)[0]
    check(0.97 < ratio < 0.98 and 0.75 < ratio4 < 0.76,
          f"thick shaft (L/D = 6.9): Timoshenko/EB = {ratio:.4f} mode 1, {ratio4:.4f} mode 4")
    for n in (1, 2, 3, 4):
        t = get(0.254, 16, n)
        fe, timo, eb = float(t["fe_timoshenko_hz"]), float(t["timoshenko_hz"]), float(t["euler_bernoulli_hz"])
        if abs(fe - timo) > 0.1 * abs(timo - eb):
            fail(f"mode {n}: 16 elements ({fe}) not ten times closer to Timoshenko ({timo}) than EB ({eb})")
    print("  ok: thick shaft, 16 elements: the FE error is below a tenth of the Timoshenko-EB gap, modes 1-4")
    slender = closed_forms(1.0, 1)[2] / closed_forms(1.0, 1)[0]
    check(slender > 0.998, f"slender shaft (L/D = 27): Timoshenko/EB = {slender:.4f} mode 1")
    # observed order of convergence from 16 to 32 elements, thick shaft, mode 2
    def order(col, ref_index, L=0.254, n=2):
        exact = closed_forms(L, n)[ref_index]
        e16 = abs(float(get(L, 16, n)[col]) / exact - 1)
        e32 = abs(float(get(L, 32, n)[col]) / exact - 1)
        return math.log2(e16 / e32)
    p_eb, p_ray, p_timo = order("fe_euler_bernoulli_hz", 0), order("fe_rayleigh_hz", 1), order("fe_timoshenko_hz", 2)
    check(3.8 < p_eb < 4.2 and 3.8 < p_ray < 4.2,
          f"EB and Rayleigh elements converge with order 4 (observed {p_eb:.2f}, {p_ray:.2f})")
    check(1.8 < p_timo < 2.3, f"Timoshenko elements with shear converge with order 2 (observed {p_timo:.2f})")
    above = all(float(r["fe_timoshenko_hz"]) > closed_forms(float(r["length_m"]), int(r["mode"]))[2] for r in rows)
    check(above, "consistent mass: every element frequency lies above the closed form (Rayleigh-Ritz upper bound)")
    # the same shaft as Simbody node bodies (16 elements, rigid-half-element node inertia)
    m, _ = read_csv(os.path.join(out, "ch1", "simbody", "modes.csv"))
    f = m["damped_frequency_hz"]
    pairs = max(abs(f[2 * k + 1] / f[2 * k] - 1) for k in range(4))
    check(pairs < 1e-6, f"Simbody shaft: each bending frequency twice, one per plane ({pairs:.1e})")
    errs = [f[2 * (n - 1)] / closed_forms(0.254, n)[2] - 1 for n in (1, 2, 3, 4)]
    check(all(-0.025 < e < 0 for e in errs) and errs == sorted(errs, reverse=True),
          "Simbody node bodies (lumped mass): below Timoshenko theory, by " + ", ".join(f"{e:+.2%}" for e in errs))


# --------------------------------------------------------------------------- chapter 2
def overhung_disk(spin):
    """Closed form: rigid disk (m, I_p, I_d) on a massless Euler-Bernoulli cantilever, tip
    stiffness [[12, -6L], [-6L, 4L^2]] EI/L^3; whirl at omega: (k11 - m w^2)(k22 - I_d w^2
    + s I_p spin w) - k12^2 = 0, s = +1 forward, -1 backward. Positive roots, ascending."""
    import numpy as np
    EI, L = 207e9 * math.pi * 0.01 ** 4 / 4, 0.3
    m, Ip, Id = 1.84, 0.0018, 0.0009
    k11, k12, k22 = 12 * EI / L ** 3, -6 * EI / L ** 2, 4 * EI / L
    out = {}
    for s, name in ((1, "forward"), (-1, "backward")):
        c = [m * Id, -m * s * Ip * spin, -(m * k22 + k11 * Id), s * k11 * Ip * spin, k11 * k22 - k12 ** 2]
        out[name] = sorted(x.real for x in np.roots(c) if abs(x.imag) <= 1e-9 * abs(x) and x.real > 0)
    return out


def chapter2(out):
    _, rows = read_csv(os.path.join(out, "ch2", "disk", "campbell.csv"))
    speeds = sorted({float(r["speed_rad_s"]) for r in rows})
    worst = 0
    for w in speeds:
        exact = overhung_disk(w)
        fe = {}
        for r in rows:
            if float(r["speed_rad_s"]) == w:
                fe.setdefault(r["whirl"], []).append(float(r["damped_frequency_rad_s"]))
        if w == 0:  # degenerate pairs: the labels are arbitrary, compare the frequencies
            got, ref = sorted(sum(fe.values(), [])), sorted(exact["forward"] + exact["backward"])
        else:
            if sorted(fe) != ["backward", "forward"] or len(fe["forward"]) != 2:
                fail(f"overhung disk at {w} rad/s: whirl labels {fe}")
            got, ref = sorted(fe["forward"]) + sorted(fe["backward"]), exact["forward"] + exact["backward"]
        worst = max(worst, max(abs(a / b - 1) for a, b in zip(got, ref)))
    check(worst < 1e-3, f"overhung disk, 0-3000 rad/s: forward and backward whirl of both pairs = closed form "
                        f"({worst:.1e})")
    at = lambda w, whirl: sorted(float(r["damped_frequency_rad_s"]) for r in rows
                                 if float(r["speed_rad_s"]) == w and r["whirl"] == whirl)
    slope_tilt = (at(100.0, "forward")[1] - at(100.0, "backward")[1]) / (2 * 100.0)
    slope_trans = (at(100.0, "forward")[0] - at(100.0, "backward")[0]) / (2 * 100.0)
    check(0.9 < slope_tilt <= 1.0 and slope_trans < 0.05,
          f"initial splitting rate: tilt mode {slope_tilt:.3f} (I_p / 2 I_d = 1), translation mode {slope_trans:.3f}")
    modes, _ = read_csv(os.path.join(out, "ch2", "modes", "modes.csv"))
    over = sum(1 for z in modes["damping_ratio"] if z > 0.99)
    check(over >= 4, f"paper's bearing damping (c = 3000 N s/m): {over} of the first 10 modes overdamped")
    tors = [(f, z) for f, z, t in zip(modes["damped_frequency_hz"], modes["damping_ratio"], modes["type"])
            if t == "torsional"]
    check(len(tors) == 1 and 800 < tors[0][0] < 950 and tors[0][1] < 0.1,
          f"one lightly damped torsional (mesh) mode: {tors[0][0]:.1f} Hz, zeta {tors[0][1]:.3f}")
    c, rows = read_csv(os.path.join(out, "ch2", "campbell", "campbell.csv"))
    speeds = sorted(set(c["speed_rad_s"]))
    nmodes = int(max(c["mode"]))
    at = {(float(r["speed_rad_s"]), int(r["mode"])): r for r in rows}
    freq = lambda w, m: float(at[(w, m)]["damped_frequency_rad_s"])
    # (a) the four rigid-shaft bearing modes hardly feel the spin
    drift = max(abs(freq(speeds[-1], m) / freq(0.0, m) - 1) for m in (1, 2, 3, 4))
    check(drift < 5e-4, f"modes 1-4 (shafts translating on the bearings) move by {drift:.1e} over the speed range")
    # (b) gyroscopic splitting: above 1000 rad/s, the highest forward branch rises and the
    # lowest backward branch falls, starting from a degenerate pair at zero speed
    f0 = sorted(freq(0.0, m) for m in range(1, nmodes + 1))
    check(abs(f0[-1] / f0[-2] - 1) < 1e-8, f"at zero speed the top pair is degenerate ({f0[-2]:.3f}, {f0[-1]:.3f} rad/s)")
    fwd, bwd = [], []
    for w in speeds[1:]:
        fw = [freq(w, m) for m in range(1, nmodes + 1) if at[(w, m)]["whirl"] == "forward" and freq(w, m) > 1000]
        bw = [freq(w, m) for m in range(1, nmodes + 1) if at[(w, m)]["whirl"] == "backward" and freq(w, m) > 1000]
        fwd.append(max(fw))
        bwd.append(min(bw))
    check(all(b > a for a, b in zip(fwd, fwd[1:])) and fwd[0] > f0[-1],
          f"forward whirl rises with speed ({f0[-1]:.1f} -> {fwd[-1]:.1f} rad/s)")
    check(all(b < a for a, b in zip(bwd, bwd[1:])),
          f"backward whirl falls with speed (lowest backward gyroscopic branch -> {bwd[-1]:.1f} rad/s)")
    slope = (fwd[0] - f0[-1]) / speeds[1]
    check(0 < slope < 1, f"splitting rate d omega / d Omega = {slope:.3f} of the top forward mode (< 1: "
                         f"only part of its kinetic energy is disk tilting)")
    # (c) critical speeds: crossings omega = Omega of every mode curve, interpolated here
    crit, _ = read_csv(os.path.join(out, "ch2", "campbell", "critical_speeds.csv"))
    mine = {}
    for m in range(1, nmodes + 1):
        g = [freq(w, m) - w for w in speeds]
        for i in range(len(speeds) - 1):
            if g[i] > 0 >= g[i + 1]:
                mine[m] = speeds[i] + g[i] / (g[i] - g[i + 1]) * (speeds[i + 1] - speeds[i])
    worst = max(abs(mine[int(m)] - s) for m, s in zip(crit["mode"], crit["speed_rad_s"]))
    check(len(mine) == len(crit["mode"]) and worst < 1.0,
          f"{len(mine)} 1x critical speeds, as interpolated here from campbell.csv to {worst:.2f} rad/s")


# --------------------------------------------------------------------------- chapter 3
LG, LC, L_ROD, CRANK_SPEED = 0.59997, 0.0059997, 1.0, -100.0


def rigid(phi0):
    """Closed-form kinematics of the quick return (law of sines): x_r1 and phi."""
    x = math.sqrt(LG * LG + LC * LC - 2 * LG * LC * math.sin(phi0))
    return x, math.atan2(LC * math.cos(phi0), LG - LC * math.sin(phi0))


def eb_rod_in_plane(count=1):
    """Euler-Bernoulli in-plane frequencies [Hz] of the rod held at crank angle 0: pinned
    at A, simply supported at the joint x_r1(0), free at B. Span solutions
    W = a cos bx + b sin bx + c cosh bx + d sinh bx, 8 conditions, det(b) = 0."""
    import numpy as np
    EI, rhoA = 70e9 * 0.5208e-6, 7.15
    a = rigid(0.0)[0]

    def rows(b, x):
        c, s, ch, sh = math.cos(b * x), math.sin(b * x), math.cosh(b * x), math.sinh(b * x)
        return np.array([[c, s, ch, sh], [-b * s, b * c, b * sh, b * ch], [-b * b * c, -b * b * s, b * b * ch, b * b * sh],
                         [b ** 3 * s, -b ** 3 * c, b ** 3 * sh, b ** 3 * ch]])

    def det(b):
        M = np.zeros((8, 8))
        A0, Aa, B0, BL = rows(b, 0), rows(b, a), rows(b, 0), rows(b, L_ROD - a)
        M[0, :4], M[1, :4], M[2, :4], M[3, 4:] = A0[0], A0[2], Aa[0], B0[0]   # v = M = 0 at A; v = 0 at J
        M[4, :4], M[4, 4:] = Aa[1], -B0[1]                                   # slope and moment continuous at J
        M[5, :4], M[5, 4:] = Aa[2], -B0[2]
        M[6, 4:], M[7, 4:] = BL[2], BL[3]                                    # M = Q = 0 at B
        return np.linalg.det(M / np.abs(M).max(axis=1, keepdims=True))

    roots, grid = [], [0.5 + 0.005 * i for i in range(4000)]
    for lo, hi in zip(grid, grid[1:]):
        if det(lo) * det(hi) < 0:
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                lo, hi = (lo, mid) if det(lo) * det(mid) <= 0 else (mid, hi)
            roots.append(0.5 * (lo + hi))
    return [b * b * math.sqrt(EI / rhoA) / (2 * math.pi) for b in roots[:count]]


def chapter3(out):
    m6, _ = read_csv(os.path.join(out, "ch3", "modes", "modes.csv"))
    m10, _ = read_csv(os.path.join(out, "ch3", "modes10", "modes.csv"))
    f_in = eb_rod_in_plane()[0]
    f_out = 1.87510407 ** 2 / (2 * math.pi * (L_ROD - rigid(0.0)[0]) ** 2) * math.sqrt(70e9 * 0.5208e-6 / 7.15)
    for name, m in (("6", m6), ("10", m10)):
        f1 = m["damped_frequency_hz"][0]
        check(abs(f1 / f_in - 1) < 0.01, f"{name} elements: first mode {f1:.2f} Hz = in-plane EB two-span "
                                         f"{f_in:.2f} Hz within 1 % ({f1 / f_in - 1:+.2%})")
    f2 = m10["damped_frequency_hz"][1]
    check(abs(f2 / f_out - 1) < 0.01, f"10 elements (node at the joint): second mode {f2:.2f} Hz = EB cantilever "
                                      f"overhang {f_out:.2f} Hz within 1 % ({f2 / f_out - 1:+.2%})")
    f2 = m6["damped_frequency_hz"][1]
    check(f2 / f_out - 1 > 0.05, f"6 elements (joint inside an element): out-of-plane mode {f2:.2f} Hz, "
                                 f"{f2 / f_out - 1:+.1%} stiff")
    j, rows = read_csv(os.path.join(out, "ch3", "joint", "joint.csv"))
    t = j["time_s"]
    check(abs(t[-1] - QUICK_DURATION) < 1e-12 and len(t) == round(QUICK_DURATION / 1e-4) + 1,
          f"{len(t)} rows to t = {t[-1]} s")
    e_phi = max(abs(p - CRANK_SPEED * ti) for p, ti in zip(j["crank_angle_rad"], t))
    check(e_phi < 1e-12, f"crank angle = -100 t ({e_phi:.1e} rad)")
    e_x = max(abs(rigid(p)[0] - x) for p, x in zip(j["crank_angle_rad"], j["x_r1_m"]))
    e_a = max(abs(rigid(p)[1] - a) for p, a in zip(j["crank_angle_rad"], j["rod_angle_rad"]))
    check(e_x < 1e-12 and e_a < 1e-12, f"x_r1 and phi equal the closed form ({e_x:.1e} m, {e_a:.1e} rad)")
    e_s = max(abs(rigid(p)[0] - s) for p, s in zip(j["crank_angle_rad"], j["station_m"]))
    check(e_s < 2e-7, f"joint station s follows the rigid x_r1 to the rod's axial deflection ({e_s:.2e} m)")
    e_pos = max(max(abs(a), abs(b), abs(c)) for a, b, c in zip(j["e1_m"], j["e2_m"], j["e3_rad"]))
    e_q, e_u, e_a = (max(abs(x) for x in j[k]) for k in ("max_position_error", "max_velocity_error",
                                                          "max_acceleration_error"))
    check(e_pos <= e_q and e_q < 1e-8, f"position errors e1 e2 e3 within the constraint tolerance 1e-8 ({e_q:.1e})")
    check(e_u < 1e-8, f"velocity errors ({e_u:.1e} m/s)")
    check(e_a < 1e-6, f"acceleration errors ({e_a:.1e} m/s^2, against lc Omega^2 = {LC * 1e4:.0f} m/s^2)")
    run, _ = read_csv(os.path.join(out, "ch3", "run", "run.csv"))
    d = rel_max_diff(j["tip_v_m"], run["tip_v_m"])
    check(len(run["tip_v_m"]) == len(t) and d < 1e-9,
          f"the program's TimeStepper loop and `flexmech run` give the same tip v ({d:.1e} of its peak)")
    e_js = max(abs(a - b) for a, b in zip(run["joint_station_m"], j["station_m"]))
    check(e_js < 1e-12, f"and the same joint station ({e_js:.1e} m)")
    peak = max(abs(v) for v in run["tip_v_m"])
    check(2.0e-4 < peak < 3.5e-4, f"uncoupled tip v peak {peak:.4g} m in the first {QUICK_DURATION} s")


# --------------------------------------------------------------------------- chapter 4
def by_time(path):
    c, rows = read_csv(path)
    return {round(float(r["time_s"]), 9): r for r in rows}


def chapter4(out):
    nodes = by_time(os.path.join(out, "ch4", "nodes", "run.csv"))
    modal = by_time(os.path.join(out, "ch4", "modal", "run.csv"))
    common = sorted(set(nodes) & set(modal))
    check(len(common) >= QUICK_DURATION / 2e-4, f"{len(common)} common output times")
    for key, tol in (("tip_v_m", 0.01), ("tip_w_m", 0.015)):
        a = [float(nodes[t][key]) for t in common]
        b = [float(modal[t][key]) for t in common]
        d = rel_max_diff(b, a)
        check(d < tol, f"modal against node scene: {key} within {tol:.1%} of its peak ({d:.2%})")
    # Eq. (31) read off the runs: the rod-frame tip v minus the pin-frame tip v is the rigid
    # rotation v_J L / x_r1, and v_J is the shaft end's lateral uy at station 11.
    worst, peak = 0, 0
    for t in common:
        r = nodes[t]
        vj = (float(r["tip_v_m"]) - float(r["tip_v_pin_m"])) * float(r["joint_station_m"]) / L_ROD
        worst = max(worst, abs(vj - float(r["driven_n5_uy_m"])))
        peak = max(peak, abs(float(r["driven_n5_uy_m"])))
    check(worst < 0.01 * peak, f"(tip v - tip v_pin) x_r1 / L = shaft uy at station 11 ({worst / peak:.1e} of "
                               f"its peak {peak:.3g} m)")
    unc = by_time(os.path.join(out, "ch3", "run", "run.csv"))
    pc = max(abs(float(r["tip_v_m"])) for r in nodes.values())
    pu = max(abs(float(r["tip_v_m"])) for r in unc.values())
    pp = max(abs(float(r["tip_v_pin_m"])) for r in nodes.values())
    check(pc > 2 * pu and pp < pu, f"coupled tip v peak {pc:.3g} m > 2x uncoupled {pu:.3g} m; "
                                   f"in the pin frame {pp:.3g} m < uncoupled")
    cpu = [json.load(open(os.path.join(out, "ch4", n, "record.json")))["cpu_time_s"] for n in ("nodes", "modal")]
    check(cpu[1] < 0.25 * cpu[0], f"modal run CPU {cpu[1]:.2f} s < a quarter of the node run's {cpu[0]:.2f} s")


# --------------------------------------------------------------------------- chapter 5
def compare(out, name):
    sim, _ = read_csv(os.path.join(out, "ch5", name, "simbody.csv"))
    ref, _ = read_csv(os.path.join(out, "ch5", name, "reference.csv"))
    check(len(sim["time_s"]) == len(ref["time_s"]) and
          max(abs(a - b) for a, b in zip(sim["time_s"], ref["time_s"])) < 1e-12, f"{name}: same output times")
    return sim, ref


def rel_rms_diff(a, b):
    peak = max(max(abs(x) for x in a), max(abs(x) for x in b))
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)) / len(a)) / peak


def chapter5(out):
    sim, ref = compare(out, "uncoupled")
    peak = max(max(abs(x) for x in sim["tip_v_m"]), max(abs(x) for x in ref["tip_v_m"]))
    dmax = max(abs(a - b) for a, b in zip(sim["tip_v_m"], ref["tip_v_m"])) / peak
    drms = rel_rms_diff(sim["tip_v_m"], ref["tip_v_m"])
    check(dmax < 0.07 and drms < 0.025, f"uncoupled, 6 elements: tip v max {dmax:.2%}, RMS {drms:.2%} of the peak")
    e_x = max(abs(rigid(p)[0] - x) for p, x in zip(ref["reference_crank_angle_rad"], ref["reference_joint_x_r1_m"]))
    check(e_x < 1e-12, f"the reference's joint position is the closed-form x_r1 ({e_x:.1e} m)")
    e_h = max(abs(x) for x in ref["reference_energy_residual_J"])
    check(e_h < 1e-7, f"reference energy balance H - H0 - W within {e_h:.1e} J")
    sim12, ref12 = compare(out, "uncoupled12")
    peak12 = max(max(abs(x) for x in sim12["tip_v_m"]), max(abs(x) for x in ref12["tip_v_m"]))
    d12 = max(abs(a - b) for a, b in zip(sim12["tip_v_m"], ref12["tip_v_m"])) / peak12
    check(d12 < dmax / 2, f"12 elements: tip v max {d12:.2%}: the two models converge to each other (< half of 6)")
    sim, ref = compare(out, "uncoupled12_lumped")
    d12l = max(abs(a - b) for a, b in zip(sim["tip_v_m"], ref["tip_v_m"])) / peak12
    check(d12l < d12, f"12 elements, the reference with the Simbody rod's lumped mass: {d12l:.2%} (closer)")
    sim, ref = compare(out, "coupled")
    for key, tol in (("tip_v_m", 0.01), ("tip_w_m", 0.02), ("tip_gamma_rad", 0.02)):
        peak = max(max(abs(x) for x in sim[key]), max(abs(x) for x in ref[key]))
        d = max(abs(a - b) for a, b in zip(sim[key], ref[key])) / peak
        check(d < tol, f"coupled: {key} within {tol:.0%} of its peak ({d:.2%})")


# --------------------------------------------------------------------------- main
PHYSICS = {"1": chapter1, "2": chapter2, "3": chapter3, "4": chapter4, "5": chapter5}


def main(argv):
    args = argv[1:]
    chapters_to_run = "1,2,3,4,5"
    keep = None
    if "--chapters" in args:
        i = args.index("--chapters")
        chapters_to_run = args[i + 1]
        del args[i:i + 2]
    if "--keep" in args:
        i = args.index("--keep")
        keep = args[i + 1]
        del args[i:i + 2]
    if len(args) != 2:
        sys.exit(__doc__)
    source, build = (os.path.abspath(a) for a in args)
    tutorial = os.path.join(source, "examples", "tutorial")
    chapters = sorted(glob.glob(os.path.join(tutorial, "[0-9][0-9]_*.md"))) + [os.path.join(tutorial, "README.md")]
    print("code blocks and figures")
    check_code_blocks(source, chapters)
    shown = shown_figures(chapters)
    committed = {os.path.basename(p) for p in glob.glob(os.path.join(tutorial, "figures", "*.png"))}
    check(shown <= committed, f"every figure shown is committed ({sorted(shown - committed)} missing)")
    check(committed <= shown, f"every committed figure is shown ({sorted(committed - shown)} not shown)")

    work = keep or tempfile.mkdtemp(prefix="tutorial_")
    out, figures = os.path.join(work, "out"), os.path.join(work, "figures")
    if os.path.exists(figures):
        shutil.rmtree(figures)
    env = dict(os.environ, BUILD=build, OUT=out, FIGURES=figures, QUICK=f"--set run.duration={QUICK_DURATION}",
               MPLBACKEND="Agg")
    produced = set()
    order = chapters_to_run.split(",")
    if "4" in order and ("3" not in order or order.index("3") > order.index("4")):
        fail("chapter 4 compares with chapter 3's uncoupled run: run 3 before 4")
    for c in order:
        print(f"chapter {c}: examples/tutorial/tutorial.sh {c}")
        t0 = time.time()
        p = subprocess.run(["/bin/sh", os.path.join(tutorial, "tutorial.sh"), c], cwd=source, env=env,
                           capture_output=True, text=True)
        if p.returncode != 0:
            fail(f"tutorial.sh {c} exited {p.returncode}:\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}")
        print(f"  ran in {time.time() - t0:.1f} s wall")
        PHYSICS[c](out)
        produced |= {os.path.basename(f) for f in glob.glob(os.path.join(figures, "*.png"))}
    if chapters_to_run == "1,2,3,4,5":
        check(shown <= produced, f"every figure shown is made by a chapter's commands ({sorted(shown - produced)} not)")
    if not keep:
        shutil.rmtree(work)
    print("tutorial: all checks passed")


if __name__ == "__main__":
    main(sys.argv)
