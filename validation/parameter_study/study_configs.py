"""The paper's parameter study (Figs. 7-16) as scene overrides, and the extra runs
that investigate where the model and the paper disagree.

A configuration is a scene ("coupled" = examples/scenes/paper_coupled.toml,
"uncoupled" = paper_uncoupled.toml) plus a set of overrides. Overrides equal to
the scene file's own value are dropped, so identical configurations (the
baseline appears in most figures) have one key and are run once.

Modelling choices (the paper leaves them open, NOTES.md "Gaps"; the scene files
state them too): start from the undeformed state at nominal speed, speed
prescribed at station 1, E = 207 GPa for the shaft (the printed 20.7 GPa is run
as an investigation), equal rod elements, a 0.2 s window (full study).
"""
import os
import tomllib
from dataclasses import dataclass, field

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCENES = {
    "coupled": os.path.join(REPO, "examples", "scenes", "paper_coupled.toml"),
    "uncoupled": os.path.join(REPO, "examples", "scenes", "paper_uncoupled.toml"),
}

L_G = 0.59997                    # pivot distance l_g [m]
CRANK_SHORT = "0.0059997"        # l_c = 0.01 l_g
CRANK_LONG = "0.059997"          # l_c = 0.1 l_g

FULL_DURATION = 0.2              # s: the whole study (3.2 crank revolutions at 100 rad/s)
REDUCED_DURATION = 0.025         # s: the CI version (0.4 revolution, 11 tooth-passing periods)


def _lookup(doc, path):
    """Value at a dotted override path (a.b[0].c) in a parsed TOML document, or None."""
    node = doc
    for part in path.split("."):
        name, _, index = part.partition("[")
        if not isinstance(node, dict) or name not in node:
            return None
        node = node[name]
        if index:
            i = int(index.rstrip("]"))
            if not isinstance(node, list) or i >= len(node):
                return None
            node = node[i]
    return node


_scene_docs = {}


def scene_value(scene, path):
    if scene not in _scene_docs:
        with open(SCENES[scene], "rb") as f:
            _scene_docs[scene] = tomllib.load(f)
    return _lookup(_scene_docs[scene], path)


def _same_as_scene(scene, override):
    path, _, text = override.partition("=")
    base = scene_value(scene, path)
    if base is None:
        return False
    try:
        return float(text) == float(base)
    except (TypeError, ValueError):
        return text.strip('"') == str(base)


@dataclass(frozen=True)
class Config:
    scene: str
    overrides: tuple = ()        # sorted "path=value" strings that differ from the scene file

    @staticmethod
    def make(scene, *overrides):
        kept = sorted(o for o in overrides if not _same_as_scene(scene, o))
        return Config(scene, tuple(kept))

    def label(self):
        return self.scene + ("" if not self.overrides else " " + " ".join(self.overrides))


@dataclass
class Curve:
    label: str
    config: Config


@dataclass
class Figure:
    name: str                    # file stem: fig07 ...
    title: str
    curves: list = field(default_factory=list)
    quantities: tuple = ("tip_v_m",)
    # The sweep that runs this figure's new points: (scene, fixed overrides, varied path).
    sweep: tuple = None


def _sweep_figure(name, title, scene, path, values, labels, fixed=(), unit_label=""):
    curves = [Curve(f"{lab}{unit_label}", Config.make(scene, *fixed, f"{path}={v}")) for v, lab in zip(values, labels)]
    return Figure(name, title, curves, sweep=(scene, tuple(fixed), path))


def figures(reduced=False):
    """Figs. 7-16 of the paper, Fig. 9 with five quantities, and the Eq. (28) comparison.
    The reduced set keeps, per claim, the extreme values the claim is about."""
    r = reduced
    figs = []
    el = ["2", "4", "6", "8"] if not r else ["2", "6"]
    all_el = ["2", "4", "6", "8"]     # uncoupled runs are cheap: all four in both versions
    figs.append(_sweep_figure("fig07", "Fig. 7: uncoupled, rod elements", "uncoupled", "mechanism.rod.elements",
                              all_el, all_el, unit_label=" elements"))
    figs.append(_sweep_figure("fig08", "Fig. 8: coupled, rod elements", "coupled", "mechanism.rod.elements",
                              el, el, unit_label=" elements"))
    figs.append(Figure("fig09", "Fig. 9: coupled and uncoupled tip deflections",
                       [Curve("coupled", Config.make("coupled")), Curve("uncoupled", Config.make("uncoupled"))],
                       quantities=("tip_u_m", "tip_v_m", "tip_w_m", "tip_beta_rad", "tip_gamma_rad")))
    crank = [CRANK_SHORT, CRANK_LONG]
    fig10 = Figure("fig10", "Fig. 10: crank length, coupled and uncoupled", sweep=None)
    for scene in ("coupled", "uncoupled"):
        for v, lab in zip(crank, ["0.01 l_g", "0.1 l_g"]):
            fig10.curves.append(Curve(f"{scene}, l_c = {lab}", Config.make(scene, f"mechanism.crank.length={v}")))
    figs.append(fig10)
    kb = ["1e6", "1e7", "1e8", "1e9"]
    figs.append(_sweep_figure("fig11", "Fig. 11: bearing stiffness k_b [N/m]", "coupled", "bearing.k",
                              kb, ["k_b = " + k for k in kb]))
    figs[-1].curves.append(Curve("uncoupled", Config.make("uncoupled")))
    cb = ["0", "1500", "3000", "4500"] if not r else ["0", "3000"]
    figs.append(_sweep_figure("fig12", "Fig. 12: bearing damping c_b [N s/m]", "coupled", "bearing.c",
                              cb, ["c_b = " + c for c in cb]))
    kh = ["1e6", "1e7", "1e8", "1e9"] if not r else ["1e6", "1e8"]
    figs.append(_sweep_figure("fig13", "Fig. 13: mesh stiffness k_h [N/m]", "coupled", "gear_pairs[0].mesh_stiffness",
                              kh, ["k_h = " + k for k in kh]))
    pa = ["0", "22.5", "45"] if not r else ["0", "45"]
    figs.append(_sweep_figure("fig14", "Fig. 14: pressure angle [deg]", "coupled", "gear_pairs[0].pressure_angle_deg",
                              pa, ["phi_p = " + p for p in pa]))
    te = ["0", "9e-5", "5.4e-4", "9e-4"] if not r else ["0", "9e-4"]
    te_path = "gear_pairs[0].transmission_error[0].amplitude"
    figs.append(_sweep_figure("fig15", "Fig. 15: transmission error e [m] at k_b = 1e7 N/m", "coupled", te_path,
                              te, ["e = " + e for e in te], fixed=("bearing.k=1e7",)))
    # Claim 9's first half (the paper shows no figure): the same amplitudes at k_b = 1e6.
    figs.append(_sweep_figure("fig15_kb1e6", "Transmission error e [m] at k_b = 1e6 N/m (claim 9, no figure in the paper)",
                              "coupled", te_path, te, ["e = " + e for e in te]))
    rs = ["0.00925", "0.0185", "0.02775"]
    figs.append(_sweep_figure("fig16", "Fig. 16: shaft radius [m]", "coupled", "sections.shaft.radius",
                              rs, ["r = " + x for x in rs]))
    if not r:
        eq28 = Figure("eq28", "Printed Eq. (28) against the exact triangle at l_c = 0.1 l_g")
        for scene in ("coupled", "uncoupled"):
            for g in ("law-of-sines", "printed-eq28"):
                eq28.curves.append(Curve(f"{scene}, {g}", Config.make(scene, f"mechanism.crank.length={CRANK_LONG}",
                                                                       f'mechanism.geometry="{g}"')))
        figs.append(eq28)
        figs.append(investigations())
    return figs


# No motor: the drive train keeps its initial 100 rad/s only by its inertia. The scene's
# drive-power probe (probes[13]) needs a drive, so it becomes a kinetic-energy probe.
FREE_DRIVE = ('drive.type="free"', 'probes[13].kind="energy"', 'probes[13].quantity="kinetic"')


# Tip u and w also in the frame through the displaced pin: the scene's joint probes
# (probes[6], probes[7]) become tip probes (columns tip_u_pin_m, tip_w_pin_m).
PIN_PROBES = ('probes[6].kind="tip"', 'probes[6].quantity="u"', 'probes[6].frame="pin"',
              'probes[7].kind="tip"', 'probes[7].quantity="w"', 'probes[7].frame="pin"')
TE_LARGE = "gear_pairs[0].transmission_error[0].amplitude=9e-4"


def investigations():
    """Extra runs that look for the reasons where a claim fails (never used to tune)."""
    f = Figure("investigate", "Investigations: printed E, the drive, the frame")
    f.curves.append(Curve("coupled, E = 207 GPa", Config.make("coupled")))
    f.curves.append(Curve("coupled, printed E = 20.7 GPa", Config.make("coupled", "materials.shaft_steel.E=20.7e9")))
    f.curves.append(Curve("coupled, free drive (no motor)", Config.make("coupled", *FREE_DRIVE)))
    f.curves.append(Curve("coupled, free drive, e = 9e-4 m", Config.make("coupled", *FREE_DRIVE, TE_LARGE)))
    f.curves.append(Curve("coupled, tip u and w also in the pin frame", Config.make("coupled", *PIN_PROBES)))
    f.curves.append(Curve("uncoupled", Config.make("uncoupled")))
    return f


def unique_configs(figs):
    seen = []
    for f in figs:
        for c in f.curves:
            if c.config not in seen:
                seen.append(c.config)
    return seen
