#!/usr/bin/python3
"""Bad input as a new user gives it, against the README's promise: exit 2, a message that
names the place (file:line: key '...', the --set or --vary that brought the value, or the
command-line option) and nothing written. The corpus is built here: the files of
tests/scenes/malformed, every numeric key of the shipped scenes with values of the
wrong type or out of range (once in the file, once by --set), and one case for each
class of issue 15 (deep nesting, huge counts, clamped numbers, corrupt CSV headers,
unusable outputs, options out of range).

   test_flexmech_malformed.py FLEXMECH_EXE SCENES_DIR MALFORMED_DIR"""
import concurrent.futures
import os
import re
import sys
import tempfile

from flexmech_cli_testing import Checks

EXE, SCENES, MALFORMED = sys.argv[1], sys.argv[2], sys.argv[3]
ROTOR = os.path.join(SCENES, "paper_geared_rotor.toml")
COUPLED = os.path.join(SCENES, "paper_coupled.toml")
checks = Checks(EXE)
check = checks.check


def key_lines(text):
    """{key path: line number} of every `key = value` line outside inline tables, with
    arrays of tables numbered as the reader names them (disks[1].mass)."""
    lines, table, counts, indexed = {}, "", {}, {}
    for n, line in enumerate(text.splitlines(), 1):
        s = line.split("#", 1)[0].strip()
        m = re.match(r"^\[\[([^\]]+)\]\]$", s)
        if m:  # [[gear_pairs.transmission_error]] belongs to the last [[gear_pairs]]
            name = m.group(1).strip()
            parent, _, leaf = name.rpartition(".")
            full = indexed.get(parent, parent) + "." + leaf if parent else name
            counts[full] = counts.get(full, -1) + 1
            table = indexed[name] = f"{full}[{counts[full]}]"
            continue
        m = re.match(r"^\[([^\]]+)\]$", s)
        if m:
            table = m.group(1).strip()
            continue
        m = re.match(r"^([A-Za-z0-9_]+)\s*=\s*(.+)$", s)
        if m and not m.group(2).startswith("{"):
            lines[(table + "." if table else "") + m.group(1)] = (n, m.group(2))
    return lines


def with_value(text, line, key, value):
    out = text.splitlines()
    out[line - 1] = f"{key} = {value}"
    return "\n".join(out) + "\n"


NUMBER = re.compile(r"^-?[0-9][0-9_.eE+-]*$")
# Wrong for every numeric key: the type, or a number no double (or int64) holds.
BAD_IN_FILE = ['"text"', "99999999999999999999"]
BAD_BY_SET = ["1e400", "1e-400"]

cases = []  # (label, args, expected exit, [fragments the message must hold], output dir to stay absent or None)


def add(label, args, fragments, code=2, out=None):
    cases.append((label, args, code, fragments, out))


with tempfile.TemporaryDirectory() as d:
    counter = [0]

    def fresh():
        counter[0] += 1
        return os.path.join(d, f"out_{counter[0]}")

    def scene_file(text, name):
        path = os.path.join(d, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    # 1. The project's malformed files, through the command.
    for name in sorted(os.listdir(MALFORMED)):
        if name.endswith(".toml"):
            path = os.path.join(MALFORMED, name)
            out = fresh()
            add(f"malformed/{name}", ["run", path, "-o", out], [path + ":"], out=out)

    # 2. Every numeric key of the shipped scenes: bad values in the file (file:line: key)
    #    and by --set (the key and the option).
    for scene, keep in [(ROTOR, lambda k: True), (COUPLED, lambda k: k.startswith(("mechanism", "sections.rod",
                                                                                     "materials.rod")))]:
        text = open(scene).read()
        for key, (line, value) in sorted(key_lines(text).items()):
            if not NUMBER.match(value.strip()) or not keep(key):
                continue
            leaf = key.rsplit(".", 1)[-1]
            for i, bad in enumerate(BAD_IN_FILE):
                path = scene_file(with_value(text, line, leaf, bad), f"{os.path.basename(scene)[:-5]}_{key}_{i}.toml")
                out = fresh()
                add(f"{key} = {bad} in the file", ["run", path, "-o", out], [f"{path}:{line}: key '{key}'"], out=out)
            for bad in BAD_BY_SET:
                out = fresh()
                add(f"--set {key}={bad}", ["run", scene, "-o", out, "--set", f"{key}={bad}"],
                    [f"key '{key}'", f"--set"], out=out)

    # 3. One case for each class of the issue.
    def run_set(label, scene, sets, fragments, code=2):
        out = fresh()
        args = ["run", scene, "-o", out]
        for s in sets:
            args += ["--set", s]
        add(label, args, fragments, code, out)

    # Crashes: deep nesting (toml11 recurses per level) and hrz node inertia.
    for depth, what in [(30000, "array"), (30000, "inline table"), (65, "array"), (200, "dotted key")]:
        body = {"array": "x = " + "[" * depth + "]" * depth,
                "inline table": "x = " + "{a = " * depth + "1" + "}" * depth,
                "dotted key": "x" + ".a" * depth + " = 1"}[what]
        path = scene_file(open(ROTOR).read() + "\n" + body + "\n", f"deep_{what.replace(' ', '_')}_{depth}.toml")
        out = fresh()
        add(f"{what} nested {depth} levels", ["run", path, "-o", out], [f"{path}:", "nest deeper than 64 levels"], out=out)
    run_set("--set with an array nested 30000 levels", ROTOR, ["bearing.k=" + "[" * 30000 + "]" * 30000],
            ["bearing.k", "--set", "nest deeper than 64"])
    run_set("hrz on the geared rotor's short overhang", ROTOR, ['shafts[1].mass="hrz"'],
            ["key 'shafts[1].mass'", "--set", "node 5", "rigid-half-elements"])
    run_set("hrz on the rod of 200 elements", COUPLED, ['mechanism.rod.mass="hrz"', "mechanism.rod.elements=200"],
            ["mechanism.rod.mass", "rod node"])
    run_set("a disk whose polar inertia exceeds twice the diametral", ROTOR, ["disks[0].polar_inertia=0.01"],
            ["disks[0].polar_inertia", "at most twice"])
    # Hangs: absurd sizes are refused with the limit.
    run_set("rod elements 1e5", COUPLED, ["mechanism.rod.elements=100000"], ["mechanism.rod.elements", "at most 1000"])
    for n, fragments in [(100000, ["more than 10000 entries"]), (2000, ["shafts[0].stations", "at most 1001"])]:
        stations = ", ".join(f"{0.254 * i / n:.9g}" for i in range(n + 1))
        path = scene_file(open(ROTOR).read().replace("stations = [0.0, 0.0635, 0.127, 0.1905, 0.254]\n",
                                                      f"stations = [{stations}]\n"), f"stations_{n}.toml")
        add(f"a shaft of {n} elements", ["run", path, "-o", fresh()], [f"{path}:"] + fragments)
    run_set("transmission-error order 1e12", ROTOR, ["gear_pairs[0].transmission_error[0].order=1e12"],
            ["transmission_error[0].order", "at most 1000"])
    run_set("teeth 1e9", ROTOR, ["gear_pairs[0].gear1.teeth=1000000000", "gear_pairs[0].gear2.teeth=1000000000"],
            ["gear1.teeth", "at most 10000"])
    run_set("accuracy 1e-30 on the coupled scene", COUPLED, ["integrator.accuracy=1e-30"],
            ["integrator.accuracy", "at least 1e-14"])
    run_set("constraint tolerance 1e-30", COUPLED, ["integrator.constraint_tolerance=1e-30"],
            ["integrator.constraint_tolerance", "at least 1e-15"])
    for spec in ["0:100:100000000", "0:1e308:3", "-1e300:0:3", "0:100:1", "nan:1:3"]:
        out = fresh()
        add(f"campbell --speeds {spec}", ["campbell", ROTOR, "-o", out, "--speeds", spec], ["--speeds"], out=out)
    # Success reported for a wrong or missing result.
    run_set("an integer above 2^63", ROTOR, ["probes[3].pair=99999999999999999999"],
            ["probes[3].pair", "out of range"])
    path = scene_file(open(ROTOR).read().replace("pair = 0", "pair = 99999999999999999999"), "int_2_63.toml")
    add("an integer above 2^63 in the file", ["run", path, "-o", fresh()], [f"{path}:", "probes[3].pair", "2^63"])
    run_set("duration 1e300", ROTOR, ["run.duration=1e300"], ["run.duration", "at most 100000 s"])
    run_set("output interval 1e-300", ROTOR, ["run.output_interval=1e-300"], ["run.output_interval", "at most 10000000 rows"])
    run_set("fixed_step 1e-300", ROTOR, ["integrator.fixed_step=1e-300"], ["integrator.fixed_step", "at most 1000000000"])
    run_set("rk4-fixed with fixed_step 1e-300", ROTOR, ['integrator.type="rk4-fixed"', "integrator.fixed_step=1e-300"],
            ["integrator.fixed_step", "steps"])
    run_set("max_step 1e-300", ROTOR, ["integrator.max_step=1e-300"], ["integrator.max_step", "at most 1000000000"])
    run_set("section and sections both", ROTOR, ['shafts[0].sections=["shaft", "shaft", "shaft", "shaft"]'],
            ["shafts[0].section", "not both"])
    for name, shown in [("a,b", "comma"), ("a\nb", "newline"), ("time_s", "time_s"), ("", "empty"), ('a"b', "quote"),
                        ("a\tb", "tab")]:
        value = '"' + name.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n").replace("\t", "\\t") + '"'
        run_set(f"probe name with {shown}", ROTOR, [f"probes[0].name={value}"], ["probes[0].name", "--set"])
    text = open(ROTOR).read()
    path = scene_file(text.replace('dof = "uy"', 'dof = "uy"\nname = "tip,v"', 1), "probe_comma.toml")
    add("probe name with a comma in the file", ["run", path, "-o", fresh()], [f"{path}:", "probes[0].name", "commas"])
    for speed in ["nan", "1e308", "inf", "-1e7"]:
        out = fresh()
        add(f"modes --speed {speed}", ["modes", ROTOR, "-o", out, "--speed", speed], ["--speed"], out=out)
    for angle in ["nan", "1e300"]:
        out = fresh()
        add(f"modes --crank-angle {angle}", ["modes", COUPLED, "-o", out, "--crank-angle", angle], ["--crank-angle"], out=out)
    # Issue 17: static and response --force (an FRF's options, each bad in turn).
    jeffcott = os.path.join(os.path.dirname(MALFORMED), "jeffcott_unbalance.toml")
    for option, value in [("--force", "rotor:0.25"), ("--force", "shaft:0.25:uy"), ("--force", "rotor:x:uy"),
                          ("--force", "rotor:0.2:uy"), ("--force", "rotor:0.25:uq"), ("--frequencies", "0:10"),
                          ("--frequencies", "-5:10:3"), ("--frequencies", "0:1e400:3"), ("--speed", "nan"),
                          ("--dof", "ur")]:
        given = {"--force": "rotor:0.25:uy", "--frequencies": "0:100:3", option: value}
        out = fresh()
        add(f"response {option} {value}", ["response", jeffcott, "--shaft", "rotor", "--station", "0.25", "-o", out]
            + [a for kv in given.items() for a in kv], [option], out=out)
    out = fresh()
    add("response --frequencies without --force", ["response", jeffcott, "--shaft", "rotor", "--station", "0.25", "-o",
                                                   out, "--speeds", "1:2:2", "--frequencies", "0:100:3"],
        ["--frequencies"], out=out)
    out = fresh()
    add("response without --speeds or --force", ["response", jeffcott, "--shaft", "rotor", "--station", "0.25", "-o",
                                                 out], ["--speeds"], out=out)
    out = fresh()
    add("static on a mechanism scene", ["static", COUPLED, "-o", out], ["mechanism"], out=out)
    out = fresh()
    add("--vary the same path twice", ["sweep", ROTOR, "-o", out, "--vary", "bearing.k=1e6", "--vary", "bearing.k=1e7"],
        ["--vary", "varied twice"], out=out)
    out = fresh()
    add("--vary an unknown key", ["sweep", ROTOR, "-o", out, "--vary", "bearing.kk=1e6,1e7"], ["--vary", "bearing.kk"],
        out=out)
    out = fresh()
    add("--vary a table the scene lacks", ["sweep", ROTOR, "-o", out, "--vary", "bearinx.k=1e6"], ["--vary", "bearinx"],
        out=out)
    out = fresh()
    add("--vary a non-numeric value", ["sweep", ROTOR, "-o", out, "--vary", "bearing.k=1e6,abc"], ["--vary", "abc"], out=out)
    out = fresh()
    add("--vary a string for a number", ["sweep", ROTOR, "-o", out, "--vary", 'bearing.k=1e6,"x"'],
        ["--vary", "a number"], out=out)
    out = fresh()
    add("--vary an empty value", ["sweep", ROTOR, "-o", out, "--vary", "bearing.k=1e6,,1e7"], ["--vary", "empty value"],
        out=out)
    # Results that mislead: a 'lateral' shaft has no spin, so no gyroscopic terms.
    lateral = ['shafts[0].coordinates="lateral"', 'shafts[1].coordinates="lateral"', 'drive.type="free"',
               "gear_pairs[0].mesh_stiffness=1e8"]
    run_set("a spinning 'lateral' shaft", ROTOR, lateral, ["shafts[0].coordinates", "no gyroscopic terms"])
    out = fresh()
    add("modes --speed on 'lateral' shafts", ["modes", ROTOR, "-o", out, "--speed", "400"]
        + [a for s in lateral + ["drive.speed=0", 'probes[2].dof="ry"', 'probes[5].kind="energy"',
                                   'probes[5].quantity="kinetic"'] for a in ("--set", s)], ["--speed", "gyroscopic"], out=out)
    # Exit 1 or 3 for a user mistake.
    run_set("pivot distance 1e300", COUPLED, ["mechanism.pivot_distance=1e300", "mechanism.rod.length=1e301"],
            ["mechanism.pivot_distance", "at most 1000 m"])
    run_set("station 1e300", ROTOR, ["shafts[0].stations=[0.0, 1e300]"], ["shafts[0].stations", "1000 m"])
    run_set("drive speed 1e308", ROTOR, ["drive.speed=1e308"], ["drive.speed", "1000000 rad/s"])
    run_set("crank speed 1e308", os.path.join(SCENES, "paper_uncoupled.toml"), ["mechanism.crank.speed=1e308"],
            ["mechanism.crank.speed", "rad/s"])
    run_set("smoothing 0.7", COUPLED, ["mechanism.smoothing=0.7"], ["key 'mechanism.smoothing'", "[0, 0.5]"])
    existing = scene_file("keep me\n", "existing_file")
    add("--out naming an existing file", ["run", ROTOR, "-o", existing], ["--out", "existing file"])
    add("--out ''", ["run", ROTOR, "-o", ""], ["--out", "empty"])
    add("--out inside a file", ["run", ROTOR, "-o", "/dev/null/x"], ["--out", "is a file"])
    # Root passes every permission test; /proc refuses anyway: the place is tried, not judged.
    add("--out in /proc", ["run", ROTOR, "-o", "/proc/flexmech_out"], ["--out", "cannot be made"])
    add("--out /proc itself", ["run", ROTOR, "-o", "/proc"], ["--out", "can write into"])
    add("modes --out naming an existing file", ["modes", ROTOR, "-o", existing], ["--out", "existing file"])
    add("campbell --out ''", ["campbell", ROTOR, "-o", "", "--speeds", "0:10:2"], ["--out", "empty"])
    add("sweep --out naming an existing file", ["sweep", ROTOR, "-o", existing, "--vary", "bearing.k=1e6"],
        ["--out", "existing file"])
    # Files written on a refused input.
    for orders in ["0", "-1", "x", "1,,2", "", "1e400", "1,nan"]:
        out = fresh()
        add(f"campbell --orders '{orders}'", ["campbell", ROTOR, "-o", out, "--speeds", "0:10:2", "--orders", orders],
            ["--orders"], out=out)
    # Messages.
    add("a folder as the scene", ["run", d, "-o", fresh()], [f"{d}: is a directory"])
    add("a scene that does not exist", ["run", os.path.join(d, "none.toml"), "-o", fresh()], ["cannot open"])
    for option, value in [("--count", "0"), ("--count", "1e400"), ("--count", "-1")]:
        add(f"modes {option} {value} (a readable range)", ["modes", ROTOR, "-o", fresh(), option, value],
            [option])
    out = fresh()
    add("sweep --jobs 0", ["sweep", ROTOR, "-o", out, "--jobs", "0", "--vary", "bearing.k=1e6"], ["--jobs"], out=out)
    run_set("an error in a --set value names the option", ROTOR, ["bearing.k=-1"],
            ["key 'bearing.k' (from --set bearing.k=-1)", "zero or positive"])
    run_set("an unknown key from --set names the option", ROTOR, ["bearing.q=1"], ["bearing.q", "--set bearing.q=1",
                                                                                    "unknown key"])

    def one(case):
        label, args, code, fragments, out = case
        got, text = checks.run(*args)
        return case, got, text

    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(one, cases))
    for (label, args, code, fragments, out), got, text in results:
        problems = []
        if got != code:
            problems.append(f"exit {got}, expected {code}")
        missing = [f for f in fragments if f not in text]
        if missing:
            problems.append(f"message lacks {missing}")
        if code == 2 and out is not None and os.path.exists(out):
            problems.append(f"wrote {out}")
        if len(text) > 2000 or re.search(r"\d{40}", text):
            problems.append("message too long or with a 40-digit number")
        check(not problems, f"{label}: exit {got}" + ("" if not problems else f" -- {'; '.join(problems)}: "
                                                      f"{text.strip()[:300]!r}"))
    check(open(existing).read() == "keep me\n", "a refused --out file is left as it was")
    check(len(cases) >= 250, f"{len(cases)} cases (at least 250)")
    print(f"{len(cases)} cases")

sys.exit(checks.finish())
