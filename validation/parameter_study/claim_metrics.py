"""The measures the parameter-study claims are judged by (numpy only; unit-tested
on synthetic signals with known answers in tests/test_parameter_study_metrics.py).

Every signal is sampled on a uniform time grid t [s]; frequencies are in rad/s.
"""
import numpy as np


def rms(x):
    """Root mean square sqrt(mean(x^2))."""
    x = np.asarray(x, dtype=float)
    return float(np.sqrt(np.mean(x * x)))


def peak(x):
    """Largest magnitude max|x|."""
    return float(np.max(np.abs(np.asarray(x, dtype=float))))


def relative_rms_difference(a, b):
    """RMS(a - b) / RMS(b): how far curve a is from the reference curve b, as a
    fraction of b's size. Both must be sampled at the same times."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape:
        raise ValueError(f"curves of different lengths ({a.size} and {b.size} samples)")
    ref = rms(b)
    if ref == 0.0:
        raise ValueError("the reference curve is identically zero")
    return rms(a - b) / ref


def amplitude_at(t, x, omega):
    """Amplitude of the component of x at the frequency omega [rad/s]: the
    Hann-windowed discrete Fourier sum evaluated at exactly omega (not at the
    nearest FFT bin, so there is no scalloping loss), mean removed,
    A = 2 |sum w_n (x_n - mean) exp(-i omega t_n)| / sum w_n.
    A sinusoid A sin(omega t + phi) covering many periods gives A back."""
    t, x = np.asarray(t, dtype=float), np.asarray(x, dtype=float)
    w = np.hanning(len(x))
    s = np.sum(w * (x - x.mean()) * np.exp(-1j * omega * t))
    return float(2.0 * np.abs(s) / np.sum(w))


def spectrum(t, x):
    """Single-sided Hann-windowed amplitude spectrum: (omega [rad/s], amplitude)."""
    t, x = np.asarray(t, dtype=float), np.asarray(x, dtype=float)
    dt = float(np.mean(np.diff(t)))
    w = np.hanning(len(x))
    amp = 2.0 * np.abs(np.fft.rfft((x - x.mean()) * w)) / np.sum(w)
    return 2.0 * np.pi * np.fft.rfftfreq(len(x), dt), amp


def dominant_frequency(t, x, omega_min):
    """Frequency [rad/s] of the largest spectral peak above omega_min."""
    omega, amp = spectrum(t, x)
    keep = omega > omega_min
    return float(omega[keep][np.argmax(amp[keep])])


def forced_part(t, x, omega, harmonics=3):
    """Least-squares fit of a straight line and the first `harmonics` harmonics of
    omega [rad/s] to x: the motion forced at the crank speed (the quick-return
    kinematics are nearly sinusoidal at l_c = 0.01 l_g)."""
    t, x = np.asarray(t, dtype=float), np.asarray(x, dtype=float)
    columns = [np.ones_like(t), t - t.mean()]
    for k in range(1, harmonics + 1):
        columns += [np.sin(k * omega * t), np.cos(k * omega * t)]
    basis = np.column_stack(columns)
    coeff, *_ = np.linalg.lstsq(basis, x, rcond=None)
    return basis @ coeff


def residual_oscillation(t, x, omega, harmonics=3, t_from=0.0):
    """RMS of what is left of x over t >= t_from once its forced part (above, fitted
    over the same span) is removed: the oscillation above the crank harmonics."""
    t, x = np.asarray(t, dtype=float), np.asarray(x, dtype=float)
    keep = t >= t_from
    return rms(x[keep] - forced_part(t[keep], x[keep], omega, harmonics))


def strongest_frequency(t, x, omega_lo, omega_hi, points=4001):
    """(omega, amplitude) of the largest amplitude_at over a fine grid of
    frequencies in [omega_lo, omega_hi]: a free vibration's frequency, resolved far
    better than the FFT's 2 pi / duration."""
    grid = np.linspace(omega_lo, omega_hi, points)
    amps = [amplitude_at(t, x, w) for w in grid]
    k = int(np.argmax(amps))
    return float(grid[k]), float(amps[k])


def strictly_increasing(values):
    return all(b > a for a, b in zip(values, values[1:]))


def strictly_decreasing(values):
    return all(b < a for a, b in zip(values, values[1:]))
