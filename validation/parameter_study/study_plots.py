"""The study's PNGs: one per figure in the paper's layout (tip deflection against
time, one curve per parameter value), the same in the frame through the displaced
pin, the tooth-passing spectra of Fig. 15 and the Eq. (28) comparison."""
import os

import matplotlib

matplotlib.use("Agg")  # the build machines have no display
import matplotlib.pyplot as plt
import numpy as np

import claim_metrics as m
from study_configs import CRANK_LONG, L_G, Config

LABELS = {
    "tip_u_m": "tip u [m]", "tip_v_m": "tip v [m]", "tip_w_m": "tip w [m]",
    "tip_beta_rad": "tip beta [rad]", "tip_gamma_rad": "tip gamma [rad]",
    "tip_v_pin_m": "tip v, displaced-pin frame [m]",
}


def _columns(runs, config):
    return {k: np.asarray(v) for k, v in runs[config][1].items()}


def _panels(fig_def, runs, out, quantities, suffix, note):
    fig, axes = plt.subplots(len(quantities), 1, figsize=(8, 2.2 + 1.9 * len(quantities)), sharex=True,
                             squeeze=False)
    for curve in fig_def.curves:
        cols = _columns(runs, curve.config)
        for ax, q in zip(axes[:, 0], quantities):
            ax.plot(cols["time_s"], cols[q], label=curve.label, linewidth=1)
            ax.set_ylabel(LABELS.get(q, q))
            ax.grid(True, linewidth=0.3)
    axes[0, 0].set_title(fig_def.title + note, fontsize=10)
    axes[0, 0].legend(fontsize=7, ncol=2)
    axes[-1, 0].set_xlabel("time [s]")
    fig.tight_layout()
    path = os.path.join(out, fig_def.name + suffix + ".png")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return os.path.basename(path)


def plot_figures(figs, runs, out):
    pngs = []
    for f in figs:
        if f.name == "eq28":
            continue
        pngs.append(_panels(f, runs, out, f.quantities, "", " (paper's rod frame, Eq. 29)"))
        if f.quantities == ("tip_v_m",):
            pngs.append(_panels(f, runs, out, ("tip_v_pin_m",), "_pin", " (displaced-pin frame)"))
        if f.name.startswith("fig15"):
            pngs.append(_spectra(f, runs, out))
    return pngs


def _spectra(f, runs, out):
    fig, ax = plt.subplots(figsize=(8, 3.6))
    for curve in f.curves:
        cols = _columns(runs, curve.config)
        omega, amp = m.spectrum(cols["time_s"], cols["tip_v_m"])
        ax.semilogy(omega[1:], np.maximum(amp[1:], 1e-14), label=curve.label, linewidth=1)
    ax.axvline(2800.0, color="k", linewidth=0.5, linestyle="--")
    ax.set_xlim(0, 6000)
    ax.set_xlabel("frequency [rad/s] (dashed: tooth passing, 2800 rad/s)")
    ax.set_ylabel("amplitude of tip v [m]")
    ax.set_title(f.title + ": spectrum (Hann window)", fontsize=10)
    ax.legend(fontsize=7)
    fig.tight_layout()
    path = os.path.join(out, f.name + "_spectrum.png")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return os.path.basename(path)


def frame_error(t, crank_speed=-100.0, l_g=L_G, l_c=float(CRANK_LONG), rod_length=1.0):
    """What the printed Eq. (28) alone changes in the paper-frame tip v, for the same
    motion: v = sin(delta)(L + u_N) + cos(delta) v_N with delta = theta - phi(phi0)
    (QuickReturnMechanism.h), so switching the formula shifts v by about
    L (phi_exact - phi_printed). phi0 = crank_speed t (the driven shaft turns at
    -100 rad/s from angle 0; its torsion, below 1e-3 rad, is left out)."""
    phi0 = crank_speed * np.asarray(t)
    exact = np.arctan2(l_c * np.cos(phi0), l_g - l_c * np.sin(phi0))   # law of sines
    printed = np.arcsin(l_c * np.cos(phi0) / l_g)                       # Eq. (28) as printed
    return rod_length * (exact - printed)


def eq28_configs(scene):
    o = f"mechanism.crank.length={CRANK_LONG}"
    return (Config.make(scene, o, 'mechanism.geometry="law-of-sines"'),
            Config.make(scene, o, 'mechanism.geometry="printed-eq28"'))


def plot_eq28(runs, out):
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for k, scene in enumerate(("coupled", "uncoupled")):
        exact, printed = (_columns(runs, c) for c in eq28_configs(scene))
        t = exact["time_s"]
        axes[k].plot(t, exact["tip_v_m"], label="exact triangle (law of sines)", linewidth=1)
        axes[k].plot(t, printed["tip_v_m"], label="printed Eq. (28)", linewidth=1, linestyle="--")
        axes[k].set_ylabel(f"tip v, {scene} [m]")
        axes[2].plot(t, printed["tip_v_m"] - exact["tip_v_m"], label=scene, linewidth=1)
        if k == 1:
            axes[2].plot(t, frame_error(t), "k--", linewidth=0.8, label="frame error alone, L (phi_exact - phi_printed)")
        axes[k].legend(fontsize=7)
        axes[k].grid(True, linewidth=0.3)
    axes[2].set_ylabel("printed - exact [m]")
    axes[2].legend(fontsize=7)
    axes[2].grid(True, linewidth=0.3)
    axes[2].set_xlabel("time [s]")
    axes[0].set_title("Printed Eq. (28) against the exact geometry, l_c = 0.1 l_g (paper's rod frame)", fontsize=10)
    fig.tight_layout()
    path = os.path.join(out, "eq28.png")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return [os.path.basename(path)]


def eq28_effect(runs):
    """Numbers for the report: per scene, rel. RMS and peak differences, printed - exact."""
    rows = []
    for scene in ("coupled", "uncoupled"):
        exact, printed = (_columns(runs, c) for c in eq28_configs(scene))
        for q in ("tip_v_m", "tip_v_pin_m", "tip_gamma_rad", "joint_station_m"):
            diff = printed[q] - exact[q]
            row = {
                "scene": scene, "quantity": q,
                "peak_exact": m.peak(exact[q]), "peak_printed": m.peak(printed[q]),
                "max_abs_difference": m.peak(diff),
                "relative_rms_difference": m.relative_rms_difference(printed[q], exact[q]),
            }
            if q == "tip_v_m":  # how much of the difference the frame error alone explains
                row["rms_difference"] = m.rms(diff)
                row["rms_difference_less_frame_error"] = m.rms(diff - frame_error(exact["time_s"]))
            rows.append(row)
    return rows
