"""Two runs compared by their probes' time means (python/vibrobed/means.py)."""
import os
import tempfile
import unittest

import h5py
import numpy as np

from vibrobed import means


def write_run(path, t, bed):
    os.makedirs(path)
    with h5py.File(os.path.join(path, "probes.h5"), "w") as f:
        f["pressure_drop/time"] = t
        f["pressure_drop/bed"] = bed


class Means(unittest.TestCase):
    def test_means_agree_where_the_series_differ_only_in_phase(self):
        # Two sines of one amplitude, a quarter period apart, over whole periods: equal means (the
        # offset, exactly), instantaneous differences of sqrt(2) x amplitude.
        with tempfile.TemporaryDirectory() as d:
            t = np.linspace(0.0, 1.0, 401)
            write_run(d + "/a", t, 100.0 + 10.0 * np.sin(2 * np.pi * 4 * t))
            write_run(d + "/b", t, 100.0 + 10.0 * np.cos(2 * np.pi * 4 * t))
            (row,) = means.compare(d + "/a", d + "/b", ["pressure_drop/bed"], 0.0, 1.0)
            self.assertAlmostEqual(row["rel_diff"], 0.0, delta=0.001)
            self.assertAlmostEqual(row["max_instant"], 10.0 * np.sqrt(2) / 100.0, delta=0.002)
            self.assertEqual(means.main([d + "/a", d + "/b", "--t-start", "0", "--t-end", "1",
                                         "--series", "pressure_drop/bed", "--rtol", "0.01"]), 0)

    def test_a_shifted_mean_fails_the_tolerance(self):
        with tempfile.TemporaryDirectory() as d:
            t = np.linspace(0.0, 1.0, 11)
            write_run(d + "/a", t, np.full(11, 100.0))
            write_run(d + "/b", t, np.full(11, 102.0))
            (row,) = means.compare(d + "/a", d + "/b", ["pressure_drop/bed"], 0.0, 1.0)
            self.assertAlmostEqual(row["rel_diff"], 0.02)
            self.assertEqual(means.main([d + "/a", d + "/b", "--t-start", "0", "--t-end", "1",
                                         "--series", "pressure_drop/bed", "--rtol", "0.01"]), 1)
            # A window with no samples, or a series the runs lack, is an error (exit 2), not a pass.
            self.assertEqual(means.main([d + "/a", d + "/b", "--t-start", "2", "--t-end", "3",
                                         "--series", "pressure_drop/bed"]), 2)
            self.assertEqual(means.main([d + "/a", d + "/b", "--t-start", "0", "--t-end", "1",
                                         "--series", "monitors/bed_height"]), 2)


if __name__ == "__main__":
    unittest.main()
