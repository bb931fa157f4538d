"""Numbers that look for the reasons where a claim fails, from the study's runs and
a few extra ones (the printed shaft modulus, no motor, tip u and w in the pin frame).
Nothing here feeds back into a claim or a parameter: each function returns a table
(title, header, rows, note) for the report and the JSON record."""

import claim_metrics as m
from claims import OMEGA, OMEGA_TOOTH, TE_PATH, Data
from study_configs import FREE_DRIVE, PIN_PROBES, TE_LARGE

NODE11_UY = "driven_n5_uy_m"   # lateral displacement of the driven shaft at station 11 (the crank)
NODE11_UZ = "driven_n5_uz_m"
NODE11_ALPHA = "driven_n5_alpha_rad"   # its torsion (the crank angle's departure from the nominal spin)
ROD_MODE_BAND = (500.0, 1500.0)  # rad/s: where the rod's first in-plane mode lies (about 850 rad/s)


def _f(x, digits=4):
    return f"{x:.{digits}g}"


def free_vibration(d):
    """Claims 1 and 5: the undamped rod vibration that dominates the uncoupled tip v."""
    ref_u = d.get("uncoupled", "mechanism.rod.elements=8")
    unc = d.get("uncoupled")
    rows = []
    cases = [(f"uncoupled, {n} elements", ("uncoupled", f"mechanism.rod.elements={n}"), ref_u, "uncoupled, 8 el.")
             for n in ("2", "4", "6", "8")]
    cases += [(f"coupled, k_b = {k}", ("coupled", f"bearing.k={k}"), unc, "uncoupled")
              for k in ("1e6", "1e7", "1e8", "1e9")]
    for label, cfg, ref, ref_label in cases:
        c = d.get(*cfg)
        if c is None or ref is None:
            continue
        t, v = c["time_s"], c["tip_v_m"]
        forced = m.forced_part(t, v, OMEGA)
        w, a = m.strongest_frequency(t, v - forced, *ROD_MODE_BAND)
        ref_forced = m.forced_part(ref["time_s"], ref["tip_v_m"], OMEGA)
        rows.append([label, _f(m.peak(v)), _f(m.peak(forced)), f"{w:.1f}", _f(a),
                     f"{100 * m.relative_rms_difference(v, ref['tip_v_m']):.1f} %",
                     f"{100 * m.relative_rms_difference(forced, ref_forced):.1f} %", ref_label])
    return ("Free rod vibration and forced part of tip v (claims 1, 5)",
            ["run", "peak v [m]", "peak forced part [m]", "free vibration [rad/s]", "its amplitude [m]",
             "rel. RMS diff of v", "rel. RMS diff of forced part", "from"],
            rows,
            "Forced part: least-squares line plus 3 harmonics of 100 rad/s (claim_metrics.forced_part); free "
            "vibration: the strongest line of the rest between 500 and 1500 rad/s.")


def tooth_passing(d):
    """Claim 9: where the transmission error shows in tip v (sidebands of 2800 rad/s)."""
    rows = []
    cases = []
    for kb, fixed in (("1e6", ()), ("1e7", ("bearing.k=1e7",))):
        for e in ("0", "9e-5", "5.4e-4", "9e-4"):
            cases.append((f"k_b = {kb}, e = {e}", ("coupled", *fixed, f"{TE_PATH}={e}"), ("coupled", *fixed)))
    cases.append(("k_b = 1e6, e = 9e-4, free drive", ("coupled", *FREE_DRIVE, TE_LARGE), ("coupled", *FREE_DRIVE)))
    for label, cfg, base_cfg in cases:
        c, b = d.get(*cfg), d.get(*base_cfg)
        if c is None or b is None:
            continue
        t, v = c["time_s"], c["tip_v_m"]
        amps = [m.amplitude_at(t, v, OMEGA_TOOTH + k * OMEGA) for k in (-1, 0, 1)]
        rows.append([label, *(_f(a, 3) for a in amps), f"{m.dominant_frequency(t, v, 10 * OMEGA):.0f}",
                     _f(m.amplitude_at(t, c[NODE11_UY], OMEGA_TOOTH), 3),
                     _f(m.amplitude_at(t, c[NODE11_ALPHA], OMEGA_TOOTH), 3),
                     f"{100 * m.relative_rms_difference(v, b['tip_v_m']):.1f} %"])
    return ("Transmission error in tip v: lines at 2700, 2800, 2900 rad/s (claim 9)",
            ["run", "amp. 2700 [m]", "amp. 2800 [m]", "amp. 2900 [m]", "largest line > 1000 rad/s",
             "station 11 uy at 2800 [m]", "station 11 torsion at 2800 [rad]", "rel. RMS diff of v from e = 0"],
            rows,
            "A crank-angle oscillation at 2800 rad/s moves the pin along l_c (-sin, cos)(100 t): in tip v it "
            "becomes a 2800 rad/s carrier modulated at 100 rad/s, whose spectrum has its lines at 2800 - 100 and "
            "2800 + 100 rad/s. Torsion alpha at the crank moves the pin by l_c alpha, the tip by about "
            "l_c alpha L / l_g: at k_b = 1e6, e = 9e-4, 0.0166 rad gives 1.7e-4 m against 1.9e-4 m for the two "
            "lines together.")


def frames(d):
    """Claim 3: tip u and w in the paper's rod frame and in the frame through the displaced pin."""
    c, u = d.get("coupled", *PIN_PROBES), d.get("uncoupled")
    if c is None or u is None:
        return None
    rows = [["coupled, paper frame (Eq. 29)", _f(m.peak(c["tip_u_m"])), _f(m.peak(c["tip_w_m"])),
             _f(m.peak(c["tip_w_m"]) / m.peak(c["tip_u_m"])),
             f"{100 * m.relative_rms_difference(c['tip_u_m'], u['tip_u_m']):.0f} %"],
            ["coupled, displaced-pin frame", _f(m.peak(c["tip_u_pin_m"])), _f(m.peak(c["tip_w_pin_m"])),
             _f(m.peak(c["tip_w_pin_m"]) / m.peak(c["tip_u_pin_m"])),
             f"{100 * m.relative_rms_difference(c['tip_u_pin_m'], u['tip_u_m']):.0f} %"],
            ["uncoupled", _f(m.peak(u["tip_u_m"])), _f(m.peak(u["tip_w_m"])), "-", "-"]]
    # The paper frame's axis misses the rod's chord by about delta = (v_paper - v_pin) / L;
    # a tip at distance L then reads an axial offset of about L delta^2 / 2.
    delta = m.peak(c["tip_v_m"] - c["tip_v_pin_m"]) / 1.0
    return ("Tip u and w by frame (claim 3)",
            ["run", "peak u [m]", "peak w [m]", "w / u", "rel. RMS diff of u from uncoupled"], rows,
            f"The two frames differ by a rotation of up to {delta:.3g} rad (peak of (v_paper - v_pin) / L); "
            f"L delta^2 / 2 = {0.5 * delta * delta:.3g} m, the size of the paper-frame u.")


def drive_and_modulus(d):
    """The printed E, the drive, the pressure angle, and the shaft motion at the crank."""
    base = d.get("coupled")
    rows = []
    cases = [("coupled baseline (E = 207 GPa, prescribed speed at station 1)", ("coupled",)),
             ("coupled, printed E = 20.7 GPa", ("coupled", "materials.shaft_steel.E=20.7e9")),
             ("coupled, free drive (no motor, starts at 100 rad/s)", ("coupled", *FREE_DRIVE)),
             ("coupled, pressure angle 22.5 deg", ("coupled", "gear_pairs[0].pressure_angle_deg=22.5")),
             ("coupled, pressure angle 45 deg", ("coupled", "gear_pairs[0].pressure_angle_deg=45")),
             ("coupled, k_b = 1e9", ("coupled", "bearing.k=1e9")),
             ("coupled, c_b = 0", ("coupled", "bearing.c=0"))]
    for label, cfg in cases:
        c = d.get(*cfg)
        if c is None or base is None:
            continue
        rows.append([label, _f(m.peak(c["tip_v_m"])), _f(m.peak(c["tip_v_pin_m"])),
                     f"{100 * m.relative_rms_difference(c['tip_v_m'], base['tip_v_m']):.1f} %",
                     _f(m.peak(c[NODE11_UY]), 3), _f(m.peak(c[NODE11_UZ]), 3)])
    return ("Printed modulus, drive, pressure angle: tip v and the shaft at the crank",
            ["run", "peak v paper [m]", "peak v pin [m]", "rel. RMS diff of v from baseline",
             "peak station 11 uy [m]", "peak station 11 uz [m]"], rows, "")


def investigation_tables(runs):
    d = Data(runs)
    return [t for t in (free_vibration(d), tooth_passing(d), frames(d), drive_and_modulus(d)) if t is not None]
