#!/usr/bin/env python3
"""The library (plugin/: its installed headers, sources, CLI and Python module) holds
no data of the paper's machine and no reference a user of the library cannot follow.

    check_library_sources.py PLUGIN_DIR                 check the library's tree
    check_library_sources.py --self-test FIXTURE_DIR    check the rules on a fixture

The paper's machine (its rod, its geometry, its geared rotor) lives in
validation/paper/ (library flexmech_paper) and in the example scenes; the library's
options have no paper defaults. Comments say the reason, not where a reason was
once written down: no NOTES.md, no pitfall notes, no shared/ folder, no issue or
ticket numbers.

Allowed, and not matched by any rule: citations of the paper as the source of a
formula or a convention ("the paper's Eq. (33)", "paper section 2.2", "Fig. 7"),
and paths of files in the repository (examples/scenes/paper_coupled.toml). The few
exceptions below are tied to one file and one pattern each, with the reason.

The self-test runs the rules on a fixture tree whose lines say what they expect:
a line holding "expect-hit" must be flagged, every other line must not.
"""
import pathlib
import re
import sys

RULES = [
    ("paper function", re.compile(r"\b[Pp]aper\(|::paper\b|\bpaper::"),
     "a function or namespace named paper: the paper's data belong in validation/paper/"),
    ("paper identifier", re.compile(r"[Pp]aper[A-Z0-9]|[A-Za-z0-9_]Paper"),
     "an identifier named after the paper (Paper5, paperRodProperties, PaperGearedRotor): "
     "name what it is, keep the paper's machine in validation/paper/"),
    ("paper number", re.compile(r"0\.59997|\b0\.0429\b|0\.5208e-6|\b7\.15\b"),
     "a number of the paper's machine (l_g, m_c, the rod's I and rhoA): validation/paper/ holds them"),
    ("private note", re.compile(r"NOTES\.md|[Pp]itfall|\bshared/"),
     "a note a clone of the library does not have: state the reason instead"),
    ("ticket number", re.compile(r"\b[Ii]ssues? #?[0-9]|\b[Tt]ickets? #?[0-9]|(?<![\w&])#[0-9]+\b"),
     "an issue or ticket number: state the reason instead"),
]

# (file relative to the checked root, pattern on the line, why it is allowed)
EXCEPTIONS = [
    ("include/flexmech/element/Dofs.h", re.compile(r"\bkPaper(Shaft|Rod)Order\b"),
     "the element dof orders of the paper's Eqs. (7) and (25), a source citation that lets the "
     "published element matrices be compared"),
    ("src/scene/SceneSchema.cpp", re.compile(r'\\?"paper5\\?"'),
     'the scene value "paper5", kept and documented as a synonym of "lateral-torsion"'),
    ("src/scene/SceneSchema.cpp", re.compile(r'"(?:0\.0429|0\.5208e-6|0\.59997)"\)'),
     "a key's documented example value, taken from the example scenes (examples/scenes): an example, "
     "not a default"),
    ("src/scene/SceneModel.cpp", re.compile(r'"paper5"'),
     'the scene value "paper5", read as a synonym of "lateral-torsion"'),
]

SUFFIXES = {".h", ".cpp", ".py", ".txt", ".cmake", ".in", ".toml", ".md"}


def is_excepted(rel, line):
    for path, pattern, _ in EXCEPTIONS:
        if rel == path and pattern.search(line):
            # Only the excepted text is allowed: the rest of the line is checked.
            rest = pattern.sub("", line)
            return not any(rule.search(rest) for _, rule, _ in RULES)
    return False


def scan(root):
    """(files scanned, hits as (rel path, line number, rule name, line))."""
    files = sorted(p for p in root.rglob("*") if p.is_file() and p.suffix in SUFFIXES)
    hits = []
    for p in files:
        rel = p.relative_to(root).as_posix()
        for n, line in enumerate(p.read_text(encoding="utf-8", errors="replace").splitlines(), 1):
            for name, rule, _ in RULES:
                if rule.search(line) and not is_excepted(rel, line):
                    hits.append((rel, n, name, line.strip()))
                    break
    return files, hits


def check(root):
    files, hits = scan(root)
    headers = [p for p in files if p.suffix == ".h" and "include" in p.parts]
    # Not a check if the tree is not the library's.
    if len(headers) < 40 or len(files) < 100:
        print(f"{root}: only {len(headers)} headers and {len(files)} files: not the library's tree")
        return 1
    for rel, n, name, line in hits:
        why = next(w for r, _, w in RULES if r == name)
        print(f"{root.name}/{rel}:{n}: {name}: {line}\n    ({why})")
    print(f"{len(files)} files ({len(headers)} public headers) checked, {len(hits)} problems")
    return 1 if hits else 0


def self_test(fixture):
    files, hits = scan(fixture)
    flagged = {(rel, n) for rel, n, _, _ in hits}
    expected = set()
    for p in files:
        rel = p.relative_to(fixture).as_posix()
        for n, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1):
            if "expect-hit" in line:
                expected.add((rel, n))
    bad = 0
    for rel, n in sorted(expected - flagged):
        print(f"not flagged: {rel}:{n}")
        bad += 1
    for rel, n in sorted(flagged - expected):
        print(f"flagged but allowed: {rel}:{n}")
        bad += 1
    # Every rule must fire somewhere in the fixture, or it is not tested.
    fired = {name for _, _, name, _ in hits}
    for name, _, _ in RULES:
        if name not in fired:
            print(f"rule never fires in the fixture: {name}")
            bad += 1
    if len(expected) < len(RULES):
        print("the fixture expects fewer hits than there are rules")
        bad += 1
    print(f"self-test: {len(expected)} expected hits, {len(flagged)} flagged, {bad} problems")
    return 1 if bad else 0


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--self-test":
        sys.exit(self_test(pathlib.Path(sys.argv[2])))
    if len(sys.argv) == 2:
        sys.exit(check(pathlib.Path(sys.argv[1])))
    print(__doc__)
    sys.exit(2)
