"""The paper's ten claims (NOTES.md, section 3 of the paper) as measured quantities
with thresholds. The thresholds were fixed here before the study was run, from the
paper's own words, one rule per phrase:

  "indistinguishable", "no (visible) influence"      relative RMS difference < 2 %
  "very close", "almost coincident", "nearly match",
  "almost the same", "almost no influence"           relative RMS difference < 5 %
  "much / far / obviously larger"                    ratio of peaks > 3
  "about ten times"                                  ratio of peaks in [10/sqrt(10), 10 sqrt(10)]
  "larger", "somewhat / a little larger"             ratio of peaks > 1
  "suppresses"                                        ratio > 2 (at most half is left)
  "grows with", "suppresses" over a range            strictly monotonic

The relative RMS difference of curve a from reference b is RMS(a - b) / RMS(b) over
the whole window (claim_metrics.py). Tip v is judged in the paper's rod frame
(Eq. 29, probe tip_v_m); the same measure in the frame through the displaced pin
(tip_v_pin_m) is reported beside it for information (NOTES.md "Gaps").

`expected` is the verdict the model gives (full study) and `expected_reduced` the one
of the CI version; where the model contradicts the paper, `reason` says why (the
report shows the investigation). The CI test fails when a verdict changes.
"""
import math
from dataclasses import dataclass

import numpy as np

import claim_metrics as m
from study_configs import CRANK_LONG, Config

V_PAPER = "tip_v_m"
V_PIN = "tip_v_pin_m"
OMEGA = 100.0                  # rad/s, the nominal speed
OMEGA_TOOTH = 28 * OMEGA       # rad/s, the tooth-passing frequency (28 teeth)
INDISTINGUISHABLE = 0.02
VERY_CLOSE = 0.05
MUCH_LARGER = 3.0
SUPPRESSES = 2.0
ABOUT_TEN = (10 / math.sqrt(10), 10 * math.sqrt(10))
TE_PATH = "gear_pairs[0].transmission_error[0].amplitude"


class Data:
    """Runs by configuration; get(...) returns the CSV columns as numpy arrays or None."""

    def __init__(self, runs):
        self.runs = runs

    def get(self, scene, *overrides):
        c = Config.make(scene, *overrides)
        if c not in self.runs:
            return None
        return {k: np.asarray(v) for k, v in self.runs[c][1].items()}

    def series(self, scene, path, values, fixed=()):
        """[(value, columns)] for the values of `path` that were run."""
        out = []
        for v in values:
            cols = self.get(scene, *fixed, f"{path}={v}")
            if cols is not None:
                out.append((v, cols))
        return out


def _rel(a, b, q):
    return m.relative_rms_difference(a[q], b[q])


def _peak_ratio(a, b, q):
    return m.peak(a[q]) / m.peak(b[q])


# Each measure takes (data, q) where q is the tip-v column to judge, and returns a
# float or a list of floats (for the monotonic tests).
def c1a(d, q):
    s = d.series("uncoupled", "mechanism.rod.elements", ["4", "6", "8"])
    ref = s[-1][1]
    return max(_rel(c, ref, q) for _, c in s[:-1])


def c1b(d, q):
    return _rel(d.get("uncoupled", "mechanism.rod.elements=2"), d.get("uncoupled", "mechanism.rod.elements=8"), q)


def c2(d, q):
    s = d.series("coupled", "mechanism.rod.elements", ["2", "4", "6", "8"])
    ref = s[-1][1]    # the finest mesh that was run
    return max(_rel(c, ref, q) for _, c in s[:-1])


def _cu(d):
    return d.get("coupled"), d.get("uncoupled")


def c3a(d, q):
    c, _ = _cu(d)
    return m.peak(c[q]) / max(m.peak(c["tip_w_m"]), m.peak(c["tip_u_m"]))


def c3b(d, q):
    c, _ = _cu(d)
    return m.peak(c["tip_w_m"]) / m.peak(c["tip_u_m"])


def c3c(d, q):
    c, _ = _cu(d)
    return m.peak(c["tip_gamma_rad"]) / m.peak(c["tip_beta_rad"])


def c3d(d, q):
    c, u = _cu(d)
    return _peak_ratio(c, u, q)


def c3e(d, q):
    c, u = _cu(d)
    return _peak_ratio(c, u, "tip_gamma_rad")


def c3f(d, q):
    c, u = _cu(d)
    return _rel(c, u, "tip_u_m")


def c4a(d, q):
    return _peak_ratio(d.get("coupled", f"mechanism.crank.length={CRANK_LONG}"), d.get("coupled"), q)


def c4b(d, q):
    return _peak_ratio(d.get("uncoupled", f"mechanism.crank.length={CRANK_LONG}"), d.get("uncoupled"), q)


def c4c(d, q):
    o = f"mechanism.crank.length={CRANK_LONG}"
    return _peak_ratio(d.get("coupled", o), d.get("uncoupled", o), q)


def c5a(d, q):
    return [m.peak(c[q]) for _, c in d.series("coupled", "bearing.k", ["1e6", "1e7", "1e8", "1e9"])]


def c5b(d, q):
    return _rel(d.get("coupled", "bearing.k=1e8"), d.get("uncoupled"), q)


def c5c(d, q):
    return _rel(d.get("coupled", "bearing.k=1e9"), d.get("uncoupled"), q)


def _osc(cols, q):
    t = cols["time_s"]
    return m.residual_oscillation(t, cols[q], OMEGA, harmonics=3, t_from=0.5 * t[-1])


def c6a(d, q):
    return _osc(d.get("coupled", "bearing.c=0"), q) / _osc(d.get("coupled", "bearing.c=3000"), q)


def c6b(d, q):
    return [_osc(c, q) for _, c in d.series("coupled", "bearing.c", ["0", "1500", "3000", "4500"])]


def c7(d, q):
    ref = d.get("coupled")
    s = d.series("coupled", "gear_pairs[0].mesh_stiffness", ["1e6", "1e7", "1e9"])
    return max(_rel(c, ref, q) for _, c in s)


def c8(d, q):
    ref = d.get("coupled")
    s = d.series("coupled", "gear_pairs[0].pressure_angle_deg", ["22.5", "45"])
    return max(_rel(c, ref, q) for _, c in s)


def c9a(d, q):
    return _rel(d.get("coupled", f"{TE_PATH}=9e-4"), d.get("coupled"), q)


def _tooth(cols, q):
    return m.amplitude_at(cols["time_s"], cols[q], OMEGA_TOOTH)


def c9b(d, q):
    return [_tooth(c, q) for _, c in d.series("coupled", TE_PATH, ["0", "9e-5", "5.4e-4", "9e-4"], ("bearing.k=1e7",))]


def c9c(d, q):
    return _tooth(d.get("coupled", "bearing.k=1e7", f"{TE_PATH}=9e-4"), q) / _tooth(d.get("coupled", "bearing.k=1e7"), q)


def c9d(d, q):
    c = d.get("coupled", "bearing.k=1e7", f"{TE_PATH}=9e-4")
    return m.dominant_frequency(c["time_s"], c[q], 10 * OMEGA) / OMEGA_TOOTH


def c10a(d, q):
    return _peak_ratio(d.get("coupled", "sections.shaft.radius=0.00925"), d.get("coupled"), q)


def c10b(d, q):
    return _rel(d.get("coupled", "sections.shaft.radius=0.02775"), d.get("coupled"), q)


@dataclass
class Claim:
    id: str
    paper: str           # what the paper says
    measure: str         # what is measured
    compute: object      # (Data, q) -> float or list
    test: str            # "<", ">", "in", "increasing", "decreasing"
    threshold: object
    expected: str = "pass"
    expected_reduced: str = None      # None: same as expected
    reason: str = ""

    def judge(self, value):
        if self.test == "<":
            return value < self.threshold
        if self.test == ">":
            return value > self.threshold
        if self.test == "in":
            return self.threshold[0] <= value <= self.threshold[1]
        if self.test == "increasing":
            return m.strictly_increasing(value)
        if self.test == "decreasing":
            return m.strictly_decreasing(value)
        raise ValueError(self.test)

    def threshold_text(self):
        if self.test == "in":
            return f"in [{self.threshold[0]:.3g}, {self.threshold[1]:.3g}]"
        if self.test in ("increasing", "decreasing"):
            return f"strictly {self.test}"
        return f"{self.test} {self.threshold:.3g}"


def _fmt(value):
    if isinstance(value, list):
        return "[" + ", ".join(f"{v:.3g}" for v in value) + "]"
    return f"{value:.4g}"


CLAIMS = [
    Claim("1a", "uncoupled v: 4, 6 and 8 rod elements indistinguishable",
          "max over n = 4, 6 of rel. RMS diff of v(n) from v(8), uncoupled", c1a, "<", INDISTINGUISHABLE,
          expected="fail",
          reason="The uncoupled tip v is half forced motion, half the rod's undamped first in-plane vibration (855 "
                 "rad/s, 1.4e-4 m), started by the start from the undeformed state; the rod has no damping, so it "
                 "lasts the whole window. 4 elements put it 0.1 % lower in frequency and 4 % lower in amplitude; "
                 "over 27 periods that gives 8.3 % RMS (6 elements: 4.6 %). The forced parts agree to 3.7 % (4) "
                 "and 1.0 % (6). A plot hides this; the 2 % rule does not."),
    Claim("1b", "uncoupled v: 2 elements very close to the others",
          "rel. RMS diff of v(2) from v(8), uncoupled", c1b, "<", VERY_CLOSE, expected="fail",
          reason="2 elements put the rod's free vibration at 836 rad/s, 2.2 % below 8 elements: after 0.2 s the "
                 "two are 3.7 rad out of phase and the curves differ by their own size (97 %); the forced parts "
                 "differ by 15.6 %. The paper's initial state and window are not given; a start with less free "
                 "vibration would show closer curves."),
    Claim("2", "coupled v: 2, 4, 6, 8 elements almost coincident",
          "max over n of rel. RMS diff of v(n) from v(finest), coupled", c2, "<", VERY_CLOSE),
    Claim("3a", "coupled: v obviously larger than w and u",
          "peak|v| / max(peak|w|, peak|u|), coupled", c3a, ">", MUCH_LARGER),
    Claim("3b", "coupled: w about ten times u", "peak|w| / peak|u|, coupled", c3b, "in", ABOUT_TEN,
          expected="fail",
          reason="u at the tip is tiny and frame-dependent. The paper frame's axis misses the rod's chord by the "
                 "rigid rotation the shaft's lateral motion at the crank causes (up to 9e-4 rad), so its u (5.1e-7 "
                 "m) is mostly the geometric L delta^2/2 = 4e-7 m. In the displaced-pin frame u = 3.4e-8 m and w/u "
                 "= 726. The rod is axially stiff (EA = 1.75e8 N): w/u near 10 is reproduced in neither frame."),
    Claim("3c", "coupled: gamma far larger than beta", "peak|gamma| / peak|beta|, coupled", c3c, ">", MUCH_LARGER),
    Claim("3d", "v larger coupled than uncoupled", "peak|v| coupled / uncoupled", c3d, ">", 1.0),
    Claim("3e", "gamma larger coupled than uncoupled", "peak|gamma| coupled / uncoupled", c3e, ">", 1.0),
    Claim("3f", "axial u almost the same coupled and uncoupled",
          "rel. RMS diff of u coupled from uncoupled", c3f, "<", VERY_CLOSE, expected="fail",
          reason="Same cause as 3b: the coupled u in the paper frame is the frame's rotation (844 % from the "
                 "uncoupled u); in the pin frame it still differs by 74 %. Both are below 6e-7 m, far below v and "
                 "w."),
    Claim("4a", "longer crank (0.1 l_g) gives larger v, coupled", "peak|v|(0.1 l_g) / peak|v|(0.01 l_g), coupled",
          c4a, ">", 1.0),
    Claim("4b", "longer crank gives larger v, uncoupled", "peak|v|(0.1 l_g) / peak|v|(0.01 l_g), uncoupled",
          c4b, ">", 1.0),
    Claim("4c", "at 0.1 l_g coupled v larger than uncoupled", "peak|v| coupled / uncoupled at 0.1 l_g",
          c4c, ">", 1.0),
    Claim("5a", "stiffer bearings suppress v", "peak|v| at k_b = 1e6, 1e7, 1e8, 1e9 N/m", c5a, "decreasing", None),
    Claim("5b", "k_b = 1e8 nearly matches the uncoupled v", "rel. RMS diff of v(k_b = 1e8) from uncoupled",
          c5b, "<", VERY_CLOSE, expected="fail",
          reason="The peaks nearly match (2.99e-4 against 2.82e-4 m) but the curves do not: the rod's undamped "
                 "vibration moves from 855 rad/s (uncoupled) to 839 rad/s when the crank sits on the 1e8 N/m "
                 "rotor, and dephases over 0.2 s. The forced parts differ by 10.6 %: the shaft's own bending "
                 "compliance is comparable with 1e8 N/m."),
    Claim("5c", "k_b = 1e9 nearly matches the uncoupled v", "rel. RMS diff of v(k_b = 1e9) from uncoupled",
          c5c, "<", VERY_CLOSE, expected="fail",
          reason="Peaks match (2.92e-4 against 2.82e-4 m) and the forced parts agree to 3.8 %, within the rule; "
                 "the RMS difference of the whole curves (46 %) is the rod's free vibration at 849 against 855 "
                 "rad/s, out of phase by the end of the window."),
    Claim("6a", "undamped bearings leave the tip oscillating; damping suppresses it",
          "residual oscillation of v (RMS after removing a line and 3 harmonics of 100 rad/s, second half of "
          "the window), c_b = 0 / c_b = 3000", c6a, ">", SUPPRESSES, expected="pass", expected_reduced="fail",
          reason="Reduced (0.025 s) only: the second half of the short window (12.5-25 ms) is before the damped "
                 "rotor's start transient has decayed, so c_b = 0 and 3000 still oscillate alike (ratio near 1)."),
    Claim("6b", "more damping, less oscillation", "residual oscillation of v at c_b = 0, 1500, 3000, 4500",
          c6b, "decreasing", None),
    Claim("7", "mesh stiffness 1e6..1e9 N/m: no visible influence",
          "max over k_h of rel. RMS diff of v(k_h) from v(1e8)", c7, "<", INDISTINGUISHABLE),
    Claim("8", "pressure angle 0, 22.5, 45 deg: no visible influence",
          "max over angle of rel. RMS diff of v from v(0 deg)", c8, "<", INDISTINGUISHABLE, expected="fail",
          reason="3.0 % at 45 deg (1.6 % at 22.5 deg): the pressure angle turns the mesh force and moves the "
                 "driven shaft, which changes the shaft's motion at the crank (station 11 uz peak 2.0e-5 -> 1.7e-5 "
                 "m); the paper frame turns it into tip v. In the pin frame the difference is 1.9 % (pass). Small, "
                 "but above the 2 % rule."),
    Claim("9a", "transmission error: almost no influence at k_b = 1e6",
          "rel. RMS diff of v(e = 9e-4 m) from v(e = 0), k_b = 1e6", c9a, "<", VERY_CLOSE, expected="fail",
          reason="In the model the transmission error reaches the rod through the driven shaft's torsion: it turns "
                 "the crank at 2800 rad/s nearly independently of the bearings (2900 rad/s line 1.1e-4 m at k_b = "
                 "1e6, 9.3e-5 m at 1e7). What changes with k_b is the rest of tip v: the added oscillation is 12.9 "
                 "% of it at 1e6 and 50.5 % at 1e7, the paper's picture in relative terms, not below 5 %. Without "
                 "a motor (free drive) 7.0 %."),
    Claim("9b", "at k_b = 1e7 the tooth-passing oscillation grows with e",
          "amplitude of v at 2800 rad/s for e = 0, 9e-5, 5.4e-4, 9e-4 m, k_b = 1e7", c9b, "increasing", None),
    Claim("9c", "at k_b = 1e7 transmission error adds oscillation at 2800 rad/s",
          "amplitude of v at 2800 rad/s, e = 9e-4 / e = 0, k_b = 1e7", c9c, ">", MUCH_LARGER),
    Claim("9d", "the oscillation is at the tooth-passing frequency",
          "largest spectral peak of v above 1000 rad/s / 2800 rad/s, e = 9e-4, k_b = 1e7", c9d, "in",
          (0.97, 1.03), expected="fail", expected_reduced="pass",
          reason="The largest line is at 2889 rad/s (the FFT bin of 2900 = 2800 + 100): the crank-angle "
                 "oscillation at 2800 rad/s moves the pin along the turning crank, so tip v is a 2800 rad/s "
                 "carrier modulated at the crank speed, with lines at 2700 and 2900 rad/s (8.3e-5, 9.3e-5 m) and "
                 "little at 2800 (1.0e-6 m). In a time plot it is an oscillation at the tooth-passing frequency, "
                 "as the paper says; the spectral measure fixed before the run fails. Reduced (0.025 s): the bins "
                 "are 251 rad/s wide and the sidebands merge with 2800, so it passes."),
    Claim("10a", "thinner shaft (9.25 mm) gives a somewhat larger v", "peak|v|(9.25 mm) / peak|v|(18.5 mm)",
          c10a, ">", 1.0),
    Claim("10b", "18.5 and 27.75 mm very close", "rel. RMS diff of v(27.75 mm) from v(18.5 mm)",
          c10b, "<", VERY_CLOSE),
]


def evaluate(runs, reduced=False):
    """One row per claim: value, threshold, verdict (paper frame), the pin-frame value
    and verdict for information, and the recorded expectation."""
    d = Data(runs)
    rows = []
    for c in CLAIMS:
        row = {"id": c.id, "paper": c.paper, "measure": c.measure, "threshold_text": c.threshold_text(),
               "expected": (c.expected_reduced or c.expected) if reduced else c.expected, "reason": c.reason}
        try:
            value = c.compute(d, V_PAPER)
            pin = c.compute(d, V_PIN)
            row.update(value=value, value_text=_fmt(value), verdict="pass" if c.judge(value) else "fail",
                       pin_value=pin, pin_value_text=_fmt(pin), pin_verdict="pass" if c.judge(pin) else "fail")
        except (TypeError, KeyError, ValueError, IndexError) as e:   # a run missing or unusable
            row.update(value=None, value_text=f"not measured: {e}", verdict="error",
                       pin_value=None, pin_value_text="", pin_verdict="error")
        rows.append(row)
    return rows
