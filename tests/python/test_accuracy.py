"""Tests of the speed-against-error tool (python/vibrobed/accuracy.py).

- Series errors on records with known statistics: x_ref = 10 + sin(w t) and x = 10.5 + 2 sin(w t)
  over whole periods, whose mean error is 0.5 / 10, sd error (2 - 1) / 1 and rms difference
  sqrt(0.5^2 + 1/2) over the reference's sd 1/sqrt(2).
- The wall-time parser on a timing table as vibrobed prints it.
- A real two-run sweep of the synthetic field of tests/cli/data/tiny_map.yaml
  (f = sin(100 x) cos(100 z) e^-t, components/test/grid_pattern.cpp), frames every 5 ms: the
  reference updates the field every 5 ms, the other every 10 ms, so at the odd frames it shows
  f(t - 5 ms) instead of f(t). The frame rms error follows from the formula alone; the reference
  against itself gives zero.
"""

import io
import math
import os
import shutil
import subprocess
import tempfile
import unittest

import numpy as np

from vibrobed import accuracy

BINARY = os.environ.get("VIBROBED_BINARY", "")
SOURCE = os.environ.get("VIBROBED_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


class Statistics(unittest.TestCase):
    def test_known_mean_sd_and_rms_errors(self):
        t = np.linspace(0.0, 1.0, 2001)[:-1]  # ten whole periods of 0.1 s
        w = 2 * math.pi / 0.1
        ref = 10.0 + np.sin(w * t)
        x = 10.5 + 2.0 * np.sin(w * t)
        e = accuracy.series_errors(t, x, t, ref, 0.0)
        self.assertAlmostEqual(e["mean"], 0.05, delta=1e-9)
        self.assertAlmostEqual(e["sd"], 1.0, delta=1e-9)
        self.assertAlmostEqual(e["rms"], math.sqrt(0.25 + 0.5) / math.sqrt(0.5), delta=1e-9)
        self.assertEqual(accuracy.series_errors(t, ref, t, ref, 0.0), {"rms": 0.0, "mean": 0.0, "sd": 0.0})

    def test_wall_times_from_the_timing_table(self):
        tmp = tempfile.mkdtemp(prefix="vibrobed_acc_")
        try:
            with open(os.path.join(tmp, "run.log"), "w") as f:
                f.write("[done]     t = 0.3 s of 0.3 s (100.0%)\n"
                        "Timing breakdown (wall time in each component, set-up included):\n"
                        "component             type                         calls     seconds        %       us/call  note\n"
                        "coupling              coupling/cfd_dem               600       2.966     27.3       4942.90  \n"
                        "dem                   particles/dem                 6000       5.103     47.0        850.46  8.85e+06 particle-steps/s\n"
                        "total in components 10.851 s; stepping loop 10.859 s\n")
            self.assertEqual(accuracy.wall_times(tmp), {"coupling": 2.966, "dem": 5.103, "loop": 10.859})
        finally:
            shutil.rmtree(tmp)


@unittest.skipUnless(BINARY and os.access(BINARY, os.X_OK), "VIBROBED_BINARY is not set (run through ctest)")
class RealSweep(unittest.TestCase):
    def test_frame_errors_of_a_coarser_update(self):
        tmp = tempfile.mkdtemp(prefix="vibrobed_acc_")
        try:
            pipeline = os.path.join(SOURCE, "tests", "cli", "data", "tiny_map.yaml")
            sweep = os.path.join(tmp, "sweep.yaml")
            with open(sweep, "w") as f:
                f.write(f"output_dir: {tmp}/out\n"
                        "analysis: {t_start: 0.0, t_end: 0.05, lag: 0.01, segments: 2, z_min: 0.0, z_max: 1.0}\n"
                        "runs:\n"
                        f"  - {{name: fine, method: m, pipeline: {pipeline}}}\n"
                        f"  - {{name: coarse, method: m, pipeline: {pipeline}, set: [components.pattern.dt=0.01]}}\n")
            r = subprocess.run([BINARY, "sweep", sweep], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            self.assertEqual(r.returncode, 0, r.stdout)
            rows = {row["run"]: row for row in accuracy.compare(os.path.join(tmp, "out"), "fine", 0.0, frames="map")}
            self.assertEqual(rows["fine"]["eps_rms"], 0.0)
            self.assertTrue(math.isfinite(rows["coarse"]["wall_s"]))
            # The reference from the formula: the map's cells (20 x 16 of 2 mm, depth-averaged over
            # 3 cells of the same x and z), frames at t = 0, 5, ..., 50 ms.
            x = (np.arange(20) + 0.5) * 0.002
            z = (np.arange(16) + 0.5) * 0.002
            f_xz = np.sin(100.0 * x)[None, :] * np.cos(100.0 * z)[:, None]
            sq = []
            for k in range(11):
                t = 0.005 * k
                shown = t - 0.005 if k % 2 else t
                sq.append(np.mean((f_xz * (math.exp(-shown) - math.exp(-t))) ** 2))
            self.assertAlmostEqual(rows["coarse"]["eps_rms"], math.sqrt(np.mean(sq)), delta=1e-6)
            out = io.StringIO()
            accuracy.write_table(list(rows.values()), out)
            self.assertIn("| coarse |", out.getvalue())
        finally:
            shutil.rmtree(tmp)


if __name__ == "__main__":
    unittest.main()
