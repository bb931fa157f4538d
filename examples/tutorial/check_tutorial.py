#!/usr/bin/python3
"""The tutorial cannot rot (issue 16): run by ctest as Tutorial.CodeBlocksAreSourcesAndProgramsRun.

  check_tutorial.py SOURCE_DIR BUILD_DIR [--chapters 1,2,3,4,5] [--keep DIR]

1. Every fenced code block of examples/tutorial/*.md is preceded by a marker line
   <!-- file: PATH --> or <!-- file: PATH#REGION --> and is byte-identical to that
   file, or to the lines between "[tutorial:REGION]" and "[/tutorial:REGION]" in it
   (marker lines excluded). A block without a marker, a missing file or region, or a
   difference fails.
2. Every figure a chapter shows (![...](figures/NAME.png)) is committed, and every
   committed figure is shown.
3. examples/tutorial/tutorial.sh runs every chapter's commands, the ones the chapters
   show, with short runs (QUICK="--set run.duration=0.03"; the text states the full
   run) and figures written to a scratch directory: each figure a chapter shows must
   come out of them.
4. The physics each chapter states is asserted on those outputs, against closed
   forms and independent computations written here (not the library's).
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
    marker = re.compile(r"^<!-- file: (\S+?)(?:#(\S+))? -->$")
    blocks = 0
    for md in chapters:
        in_chapter = blocks
        lines = open(md).read().split("\n")
        i = 0
        while i < len(lines):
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
                expected = region_text(path, m.group(2))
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


# --------------------------------------------------------------------------- main
PHYSICS = {"1": chapter1}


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
    for c in chapters_to_run.split(","):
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
