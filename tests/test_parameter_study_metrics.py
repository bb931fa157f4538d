#!/usr/bin/python3
"""The parameter study's claim measures (validation/parameter_study/claim_metrics.py)
on synthetic signals whose answers are known in closed form."""
import math
import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "validation", "parameter_study"))
import claim_metrics as m  # noqa: E402

# The study's time grid: 0.2 s at 1e-4 s.
T = np.arange(2001) * 1e-4


class Rms(unittest.TestCase):
    def test_sinusoid_over_whole_periods(self):
        # 100 rad/s over 0.2 s is not whole periods; 2*pi*50 rad/s (50 Hz) is: 10 periods.
        x = 3.0 * np.sin(2 * math.pi * 50 * T[:-1])
        self.assertAlmostEqual(m.rms(x), 3.0 / math.sqrt(2), places=12)

    def test_constant_and_peak(self):
        self.assertEqual(m.rms([-2.0, 2.0, -2.0]), 2.0)
        self.assertEqual(m.peak([0.5, -4.0, 3.0]), 4.0)

    def test_relative_difference(self):
        b = np.sin(100 * T)
        self.assertAlmostEqual(m.relative_rms_difference(1.05 * b, b), 0.05, places=12)
        self.assertEqual(m.relative_rms_difference(b, b), 0.0)
        with self.assertRaises(ValueError):
            m.relative_rms_difference(b[:-1], b)
        with self.assertRaises(ValueError):
            m.relative_rms_difference(b, 0 * b)


class AmplitudeAtFrequency(unittest.TestCase):
    def test_recovers_a_tooth_passing_component_beside_a_large_slow_one(self):
        # 2800 rad/s is not on the FFT grid of a 0.2 s record (bins every 31.4 rad/s):
        # the exact-frequency sum has no scalloping loss.
        rng = np.random.default_rng(7)
        for a, phase in [(1e-6, 0.3), (4e-5, 2.0)]:
            x = 1e-3 * np.sin(100 * T) + 2e-4 + a * np.sin(2800 * T + phase) + 1e-8 * rng.standard_normal(T.size)
            self.assertAlmostEqual(m.amplitude_at(T, x, 2800.0) / a, 1.0, delta=0.01)

    def test_absent_component_is_small(self):
        x = 1e-3 * np.sin(100 * T) + 1e-5 * np.sin(2000 * T)
        self.assertLess(m.amplitude_at(T, x, 2800.0), 1e-3 * 1e-3)

    def test_dominant_frequency_above_a_floor(self):
        x = 1e-3 * np.sin(100 * T) + 2e-6 * np.sin(1300 * T) + 5e-6 * np.sin(2800 * T)
        # The FFT grid is 2 pi / 0.2 s: the answer is within half a bin.
        self.assertAlmostEqual(m.dominant_frequency(T, x, 1000.0), 2800.0, delta=math.pi / 0.2001 + 1e-9)


class ResidualOscillation(unittest.TestCase):
    def test_removes_the_forced_motion_and_keeps_a_bearing_mode(self):
        forced = 1e-3 * np.sin(100 * T + 0.4) + 3e-4 * np.cos(200 * T) + 5e-5 * np.sin(300 * T) + 1e-4 * T
        b = 2e-5
        x = forced + b * np.sin(810 * T + 1.1)
        # Over the second half (0.1 s), an 810 rad/s sinusoid has RMS b/sqrt(2) to
        # within its few percent of projection on the slow basis.
        self.assertAlmostEqual(m.residual_oscillation(T, x, 100.0, 3, 0.1) / (b / math.sqrt(2)), 1.0, delta=0.03)
        self.assertLess(m.residual_oscillation(T, forced, 100.0, 3, 0.1), 1e-12)

    def test_forced_part_is_exact_for_forced_motion(self):
        forced = 1e-3 * np.sin(100 * T + 0.4) + 3e-4 * np.cos(200 * T) + 2e-5 + 1e-4 * T
        self.assertLess(m.peak(m.forced_part(T, forced, 100.0, 3) - forced), 1e-15)

    def test_strongest_frequency_resolves_a_free_vibration(self):
        # 854.8 rad/s is between FFT bins (31.4 rad/s apart); the fine grid finds it
        # to its spacing (1000 rad/s / 4000 = 0.25 rad/s), amplitude to 1 %.
        x = 1e-3 * np.sin(100 * T) + 1.4e-4 * np.sin(854.8 * T + 0.7)
        residual = x - m.forced_part(T, x, 100.0, 3)
        w, a = m.strongest_frequency(T, residual, 500.0, 1500.0)
        self.assertAlmostEqual(w, 854.8, delta=0.25)
        self.assertAlmostEqual(a / 1.4e-4, 1.0, delta=0.01)

    def test_monotonic_helpers(self):
        self.assertTrue(m.strictly_increasing([1, 2, 3]))
        self.assertFalse(m.strictly_increasing([1, 3, 3]))
        self.assertTrue(m.strictly_decreasing([3, 2, 1]))
        self.assertFalse(m.strictly_decreasing([3, 1, 2]))


if __name__ == "__main__":
    unittest.main()
