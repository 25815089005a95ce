"""Tests of the Umf tool (python/vibrobed/umf.py).

- The fit against Ergun's equation (Ergun 1952, as in Kunii & Levenspiel ch. 3): points made
  exactly by dp = a U + b U^2 below the plateau P and P above must give back a, b and the
  analytic Umf, the root of a U + b U^2 = P.
- The ramp through `vibrobed run` on the verification column (tests/verification/pipelines/
  min_fluidization.yaml, 1768 beads) for two short levels, stopped after the first and started
  again: the second start runs only the second level (the continued run is one run: its probe is
  one series covering both levels, without repeated times), and `curve` reads both levels.
"""

import io
import json
import math
import os
import shutil
import subprocess
import tempfile
import unittest

import numpy as np

from vibrobed import umf

BINARY = os.environ.get("VIBROBED_BINARY", "")
SOURCE = os.environ.get("VIBROBED_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


class Fit(unittest.TestCase):
    def test_ergun_points_give_the_analytic_umf(self):
        a, b, weight = 700.0, 400.0, 180.0
        umf_exact = (-a + math.sqrt(a * a + 4 * b * weight)) / (2 * b)
        us = [0.05, 0.10, 0.15, 0.20, 0.30, 0.35]
        dps = [min(a * u + b * u * u, weight) for u in us]
        self.assertLess(dps[3], 0.9 * weight)  # the fixed-bed branch is the first four points
        fit = umf.fit_umf(us, dps, weight)
        self.assertEqual(fit["fixed_points"], 4)
        self.assertEqual(fit["plateau_points"], 2)
        self.assertAlmostEqual(fit["a"], a, delta=1e-8 * a)
        self.assertAlmostEqual(fit["b"], b, delta=1e-8 * b)
        self.assertAlmostEqual(fit["umf"], umf_exact, delta=1e-10)

    def test_levels_lie_end_to_end(self):
        plan = umf.levels_with_times([(0.1, 0.01, 0.005), (0.2, 0.06, 0.045)])
        self.assertEqual([p["end"] for p in plan], [0.01, 0.07])
        self.assertEqual([p["average_from"] for p in plan], [0.005, 0.025])


@unittest.skipUnless(BINARY and os.access(BINARY, os.X_OK), "VIBROBED_BINARY is not set (run through ctest)")
class Ramp(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="vibrobed_umf_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_a_stopped_ramp_continues_and_its_curve_reads_every_level(self):
        pipeline = os.path.join(SOURCE, "tests", "verification", "pipelines", "min_fluidization.yaml")
        run_dir = os.path.join(self.tmp, "ramp")
        sets = ["components.pressure_drop={type: probe/pressure_drop, every: 0.0005, spans: {bed: [0.004, 0.05]}}",
                "run.checkpoint.every=0.002"]
        levels = [(0.10, 0.004, 0.002), (0.15, 0.004, 0.002)]
        quiet = io.StringIO()
        umf.ramp(pipeline, run_dir, levels[:1], BINARY, sets, out=quiet, run_output=subprocess.DEVNULL)  # "stopped" after one level
        with open(os.path.join(run_dir, "umf_levels.json")) as f:
            saved = json.load(f)
        saved["levels"] = umf.levels_with_times(levels)  # the ramp that was meant
        with open(os.path.join(run_dir, "umf_levels.json"), "w") as f:
            json.dump(saved, f)
        log = io.StringIO()
        umf.ramp(pipeline, run_dir, levels, BINARY, sets, out=log, run_output=subprocess.DEVNULL)
        self.assertNotIn("level 1/2", log.getvalue())
        self.assertIn("level 2/2", log.getvalue())
        self.assertAlmostEqual(umf._last_time(run_dir), 0.008, delta=1e-9)
        rows, weight, fit = umf.curve(run_dir, out=io.StringIO())
        self.assertEqual([r[0] for r in rows], [0.10, 0.15])
        # A fixed bed: the pressure drop grows with U and stays below the bed's weight.
        self.assertLess(rows[0][1], rows[1][1])
        self.assertLess(rows[1][1], weight)
        # The weight per area from the packing: 1768 beads of 0.4-0.6 mm over 4 x 4 mm, about
        # 178 Pa (the verification test prints 178.4).
        self.assertGreater(weight, 150.0)
        self.assertLess(weight, 210.0)
        t = np.asarray(umf.open_run(run_dir).probes["pressure_drop"].time)
        self.assertTrue(np.all(np.diff(t) > 0))
        self.assertAlmostEqual(float(t[-1]), 0.008, delta=1e-9)

    def test_a_directory_that_is_not_a_ramp_is_refused(self):
        run_dir = os.path.join(self.tmp, "other")
        os.makedirs(run_dir)
        open(os.path.join(run_dir, "pipeline.yaml"), "w").close()
        with self.assertRaises(ValueError) as e:
            umf.ramp("x.yaml", run_dir, [(0.1, 0.01, 0.005)], BINARY, out=io.StringIO())
        self.assertIn("not a ramp to continue", str(e.exception))


if __name__ == "__main__":
    unittest.main()
