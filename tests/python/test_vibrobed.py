"""Tests of the Python package (python/vibrobed) on real outputs of the vibrobed binary.

The runs are the command-line tests' small pipelines: tests/cli/data/tiny_probe.yaml (a
bouncing ball's height every 1 ms, analytic grid fields every 10 ms) and tiny_map.yaml (frames
of an analytic field every 5 ms), and a three-run sweep of tiny_map (data/sweep.yaml). The
references are independent of the reader: the analytic field the test component writes
(f = sin(100 x) cos(100 z) exp(-t), components/test/grid_pattern.cpp), the sampling times the
pipelines ask for, free fall for the ball, sweep.csv parsed with the csv module against
sweep.h5, and the C++ PNGs decoded by matplotlib's reader (Pillow)."""

import csv
import io
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest
import warnings
from contextlib import redirect_stdout

import h5py
import numpy as np

import vibrobed
from vibrobed import plot
from vibrobed.run import parse_simple_yaml

BINARY = os.environ.get("VIBROBED_BINARY", "")
SOURCE = os.environ.get("VIBROBED_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
DATA = os.path.join(SOURCE, "tests", "cli", "data")


def pattern(x, z, t):
    return np.sin(100.0 * x) * np.cos(100.0 * z) * np.exp(-t)


def grey(eps, eps_min=0.37):
    """The C++ pictures' grey of a void fraction (components/analysis/image.hpp), from its definition."""
    s = np.clip((eps - eps_min) / (1.0 - eps_min), 0.0, 1.0)
    return np.floor(255.0 * s + 0.5)


def vibrobed_cli(*args):
    r = subprocess.run([BINARY, *args], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        raise AssertionError(f"vibrobed {' '.join(args)} exited {r.returncode}:\n{r.stdout}")
    return r.stdout


@unittest.skipUnless(BINARY and os.access(BINARY, os.X_OK), "VIBROBED_BINARY is not set (run through ctest)")
class RealRuns(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="vibrobed_python_")
        cls.probe_dir = os.path.join(cls.tmp, "probe")
        cls.map_dir = os.path.join(cls.tmp, "map")
        cls.sweep_dir = os.path.join(cls.tmp, "sweep")
        vibrobed_cli("run", os.path.join(DATA, "tiny_probe.yaml"), "-o", cls.probe_dir)
        vibrobed_cli("run", os.path.join(DATA, "tiny_map.yaml"), "-o", cls.map_dir)
        vibrobed_cli("analyze", cls.map_dir, "--t-start", "0", "--t-end", "0.05", "--lag", "0.01", "--segments", "2",
                     "--z-min", "0", "--z-max", "1")
        vibrobed_cli("sweep", os.path.join(SOURCE, "tests", "python", "data", "sweep.yaml"), "-o", cls.sweep_dir)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    # --- probes -------------------------------------------------------------------------------

    def test_probe_has_its_samples_times_and_units(self):
        run = vibrobed.open_run(self.probe_dir)
        self.assertEqual(sorted(run.probes), ["monitor"])
        monitor = run.probes["monitor"]
        # every: 0.001 over end_time 0.05, t = 0 included
        np.testing.assert_allclose(monitor.time, 0.001 * np.arange(51), rtol=0, atol=1e-12)
        self.assertEqual(monitor.units["height"], "m")
        h = monitor["height"]
        self.assertEqual(h.shape, (51,))
        # The ball starts at rest at initial_height 0.003 m and falls freely until it meets the
        # plate: h = 0.003 - g t^2 / 2 over the first 5 ms (it falls 0.12 mm, far above the plate).
        t = monitor.time[:6]
        np.testing.assert_allclose(h[:6], 0.003 - 0.5 * 9.81 * t**2, rtol=0, atol=1e-9)
        with self.assertRaisesRegex(KeyError, "no column 'nope'.*height"):
            monitor["nope"]

    def test_frames_are_the_depth_averaged_field_on_its_grid(self):
        run = vibrobed.open_run(self.map_dir)
        frames = run.frames["map"]
        self.assertEqual(len(frames), 11)  # every 0.005 s to 0.05 s
        np.testing.assert_allclose(frames.time, 0.005 * np.arange(11), atol=1e-12)
        self.assertEqual(frames.values.shape, (11, 16, 20))  # cells [20, 3, 16]: (nz, nx)
        self.assertEqual(frames.extent_mm, (0.0, 40.0, 0.0, 32.0))  # 2 mm cells
        xc, zc = 0.002 * (np.arange(20) + 0.5), 0.002 * (np.arange(16) + 0.5)
        np.testing.assert_allclose(frames.x, xc, atol=1e-15)
        for k, t in enumerate(frames.time):
            np.testing.assert_allclose(frames[k], pattern(xc[None, :], zc[:, None], t), rtol=0, atol=1e-12)
        self.assertEqual(frames.nearest(0.0124), 2)
        self.assertEqual(run.probes["map"].units["void_fraction"], "1")

    def test_fields_are_read_per_snapshot_with_their_grid(self):
        run = vibrobed.open_run(self.probe_dir)
        fields = run.fields["fields"]
        self.assertEqual(len(fields), 6)  # every 0.01 s to 0.05 s
        np.testing.assert_allclose(fields.times, 0.01 * np.arange(6), atol=1e-12)
        self.assertEqual(fields.fields, ["pattern"])
        snap = fields[3]
        self.assertAlmostEqual(snap.time, 0.03, places=12)
        self.assertEqual(list(snap.cells), [8, 2, 6])
        self.assertEqual(snap["pattern"].shape, (6, 2, 8))  # (nz, ny, nx)
        self.assertEqual(snap.units["pattern"], "1")
        x = snap.origin[0] + snap.spacing[0] * (np.arange(8) + 0.5)
        z = snap.origin[2] + snap.spacing[2] * (np.arange(6) + 0.5)
        expected = pattern(x[None, None, :], z[:, None, None], 0.03) * np.ones((1, 2, 1))
        np.testing.assert_allclose(snap["pattern"], expected, rtol=0, atol=1e-12)

    def test_pipeline_is_the_resolved_one_with_its_defaults(self):
        run = vibrobed.open_run(self.probe_dir)
        p = run.pipeline
        with open(os.path.join(self.probe_dir, "pipeline.yaml"), encoding="utf-8") as f:
            self.assertEqual(p, vibrobed.parse_pipeline(f.read()))  # the same as the run's pipeline.yaml
        self.assertEqual(p["components"]["monitor"]["type"], "probe/scalar_series")
        self.assertEqual(p["components"]["monitor"]["quantities"]["height"], {"data": "ball.height", "units": "m"})
        self.assertAlmostEqual(p["run"]["end_time"], 0.05, places=15)
        self.assertEqual(p["components"]["pattern"]["cells"], [8, 2, 6])
        self.assertIn("phase", p["components"]["shaker"])  # a schema default, filled in
        self.assertEqual(run.attrs["vibrobed_version"].count("."), 2)
        # The fallback reader gives what PyYAML gives, on every resolved pipeline here.
        for d in (self.probe_dir, self.map_dir, self.sweep_runs()[0]):
            text = vibrobed.open_run(d).pipeline_text
            self.assertEqual(parse_simple_yaml(text), vibrobed.parse_pipeline(text), d)

    def test_analysis_results_are_read_after_analyze(self):
        run = vibrobed.open_run(self.map_dir)
        self.assertIsNotNone(run.analysis)
        with open(os.path.join(self.map_dir, "analysis", "summary.txt"), encoding="utf-8") as f:
            summary = dict(line.split(": ", 1) for line in f.read().splitlines() if ": " in line)
        self.assertAlmostEqual(run.analysis["cc_mean"], float(summary["cc.mean"]), places=5)

    def test_a_run_can_be_read_while_it_writes(self):
        live = os.path.join(self.tmp, "live")
        proc = subprocess.Popen([BINARY, "run", os.path.join(DATA, "tiny_probe.yaml"), "-o", live, "--set",
                                 "run.end_time=20", "--set", "components.fields.every=0.002"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            reads, last = 0, 0
            while reads < 4:
                time.sleep(0.1)
                self.assertIsNone(proc.poll(), "the run ended before it was read 4 times")
                if not os.path.exists(os.path.join(live, "fields.h5")):
                    continue
                run = vibrobed.open_run(live)
                # Before its first sample a probe may have its group and not yet its columns.
                if "height" not in run.probes.get("monitor", {}) or "fields" not in run.fields:
                    continue
                monitor = run.probes["monitor"]
                rows = len(monitor.time)
                self.assertEqual(len(monitor["height"]), rows)
                np.testing.assert_allclose(monitor.time, 0.001 * np.arange(rows), atol=1e-9)
                self.assertGreaterEqual(rows, last)
                fields = run.fields["fields"]
                if len(fields):
                    self.assertEqual(fields[len(fields) - 1]["pattern"].shape, (6, 2, 8))
                last, reads = rows, reads + 1
        finally:
            proc.terminate()
            proc.wait()
        self.assertGreater(last, 0)

    # --- particle snapshots (the layout probe/particle_snapshot writes) -----------------------

    def test_particle_snapshots_are_read_and_other_files_skipped(self):
        d = os.path.join(self.tmp, "particles_run")
        shutil.copytree(self.probe_dir, d)
        rng = np.random.default_rng(7)
        pos = [rng.random((5, 3)), rng.random((4, 3))]
        with h5py.File(os.path.join(d, "beads.h5"), "w") as f:
            for n, (t, p) in enumerate(zip((0.0, 0.01), pos)):
                g = f.create_group(f"snapshot_{n:06d}")
                if n == 0:
                    g.attrs["time"] = t
                else:
                    g["time"] = t  # a time dataset, the other accepted form
                g["position"] = p
                g["velocity"] = -p
                g["diameter"] = np.full(len(p), 5e-4)
                g["kind"] = np.arange(len(p), dtype=np.int32)
                g["position"].attrs["units"] = "m"
                if n == 1:
                    g["angular_velocity"] = 2 * p
        with h5py.File(os.path.join(d, "unrelated.h5"), "w") as f:
            f["x"] = np.arange(3)
        with open(os.path.join(d, "broken.h5"), "w") as f:
            f.write("not HDF5")
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            run = vibrobed.open_run(d)
        self.assertTrue(any("broken.h5" in str(w.message) for w in caught))
        self.assertEqual(sorted(run.particles), ["beads"])
        self.assertEqual(sorted(run.fields), ["fields"])
        beads = run.particles["beads"]
        np.testing.assert_array_equal(beads.times, [0.0, 0.01])
        s0, s1 = beads[0], beads[1]
        self.assertEqual((len(s0), len(s1)), (5, 4))
        np.testing.assert_array_equal(s1.position, pos[1])
        np.testing.assert_array_equal(s1.velocity, -pos[1])
        np.testing.assert_array_equal(s0.diameter, np.full(5, 5e-4))
        np.testing.assert_array_equal(s0.kind, np.arange(5))
        self.assertEqual(s0.units["position"], "m")
        self.assertEqual(sorted(s1.extra), ["angular_velocity"])
        self.assertEqual(s0.extra, {})
        self.assertAlmostEqual(s1.time, 0.01)

    def test_a_directory_without_results_says_so(self):
        with self.assertRaisesRegex(FileNotFoundError, "no such results directory"):
            vibrobed.open_run(os.path.join(self.tmp, "nothing"))
        empty = os.path.join(self.tmp, "empty")
        os.makedirs(empty, exist_ok=True)
        with self.assertRaisesRegex(FileNotFoundError, "is it a results directory"):
            vibrobed.open_run(empty)

    # --- sweep ---------------------------------------------------------------------------------

    def sweep_runs(self):
        return [os.path.join(self.sweep_dir, "runs", n) for n in sorted(os.listdir(os.path.join(self.sweep_dir, "runs")))]

    def test_sweep_table_matches_its_csv(self):
        sweep = vibrobed.open_sweep(self.sweep_dir)
        with open(os.path.join(self.sweep_dir, "sweep.csv"), newline="", encoding="utf-8") as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(sweep.run, [r["run"] for r in rows])
        self.assertEqual(sweep.method, [r["method"] for r in rows])
        self.assertEqual(sweep.status, ["ok"] * 3)
        np.testing.assert_allclose(sweep.amplitude, [float(r["amplitude_m"]) for r in rows], rtol=1e-12)
        np.testing.assert_allclose(sweep.columns["cc_mean"], [float(r["cc_mean"]) for r in rows], rtol=1e-9)
        np.testing.assert_allclose(sweep.columns["diameter_mean"], [float(r["diameter_mean_m"]) for r in rows],
                                   rtol=1e-9)
        self.assertEqual(sweep.methods(), ["alpha", "beta"])
        x, y, e = sweep.series("cc_mean", "cc_std")["alpha"]
        np.testing.assert_allclose(x, [200.0, 300.0])  # mm, sorted
        self.assertEqual(len(vibrobed.open_sweep(self.sweep_dir).open_run(sweep.run[0]).frames["map"]), 11)
        with self.assertRaisesRegex(FileNotFoundError, "sweep.h5"):
            vibrobed.open_sweep(self.tmp)

    # --- plots ---------------------------------------------------------------------------------

    def test_probe_plot_draws_each_column_against_time_with_units(self):
        run = vibrobed.open_run(self.probe_dir)
        path = os.path.join(self.tmp, "probe.png")
        fig = plot.plot_probe(run, "monitor", path=path)
        ax = fig.axes[0]
        xy = ax.lines[0].get_xydata()
        np.testing.assert_array_equal(xy[:, 0], run.probes["monitor"].time)
        np.testing.assert_array_equal(xy[:, 1], run.probes["monitor"]["height"])
        self.assertEqual(ax.get_ylabel(), "height, m")
        self.assertEqual(ax.get_xlabel(), "t, s")
        self.assert_png(path)
        with self.assertRaisesRegex(KeyError, "no probe 'x'"):
            plot.plot_probe(run, "x")

    def test_frame_plot_has_mm_axes_a_colour_bar_and_the_time(self):
        run = vibrobed.open_run(self.map_dir)
        path = os.path.join(self.tmp, "frame.png")
        fig = plot.plot_frame(run, 4, path=path)
        ax, bar = fig.axes
        self.assertEqual(ax.get_xlim(), (0.0, 40.0))
        self.assertEqual(ax.get_ylim(), (0.0, 32.0))
        self.assertEqual((ax.get_xlabel(), ax.get_ylabel()), ("x, mm", "z, mm"))
        self.assertEqual(ax.get_title(), "t = 0.02 s")
        self.assertEqual(bar.get_ylabel(), "void fraction")
        image = ax.images[0]
        np.testing.assert_array_equal(image.get_array(), run.frames["map"][4])
        self.assertEqual(image.get_clim(), (0.37, 1.0))
        self.assert_png(path)
        strip = plot.plot_strip(run, times=[0.0, 0.01, 0.02], path=os.path.join(self.tmp, "strip.png"))
        self.assertEqual([a.get_title() for a in strip.axes[:3]], ["t = 0 s", "t = 0.01 s", "t = 0.02 s"])
        self.assert_png(os.path.join(self.tmp, "strip.png"))

    def test_sweep_figures_have_a_line_per_method_with_error_bars(self):
        sweep = vibrobed.open_sweep(self.sweep_dir)
        fig8 = plot.plot_fig8(sweep)
        ax = fig8.axes[0]
        self.assertEqual([t.get_text() for t in ax.get_legend().get_texts()], ["alpha", "beta"])
        x, y, _ = sweep.series("cc_mean", "cc_std")["alpha"]
        np.testing.assert_allclose(ax.lines[0].get_xydata(), np.column_stack([x, y]))
        fig9 = plot.plot_fig9(sweep)
        self.assertEqual(len(fig9.axes), 2)
        self.assertIn("diameter", fig9.axes[0].get_title())
        paths = plot.plot_sweep(sweep, os.path.join(self.tmp, "sweep_plots"))
        for p in paths:
            self.assert_png(p)

    # --- the C++ pictures, decoded by an independent reader ------------------------------------

    def test_cpp_frame_pngs_decode_and_hold_the_cells(self):
        import matplotlib.image as mpimg

        img = mpimg.imread(os.path.join(self.map_dir, "images", "map_000000.png"))
        self.assertEqual(img.ndim, 2)  # greyscale
        cells = grey(pattern(0.002 * (np.arange(20) + 0.5)[None, :], 0.002 * (np.arange(16) + 0.5)[:, None], 0.0))
        # 20 x 16 cells, 16 px each (automatic scale), z up: find the block among the pixels.
        expected = np.kron(cells[::-1], np.ones((16, 16)))
        self.assertTrue(self.contains(np.round(img * 255.0), expected), "cells not found in the frame PNG")
        self.assertTrue(img.shape[0] > 256 + 40 and img.shape[1] > 320 + 60)  # room for axes and the bar
        strip = mpimg.imread(os.path.join(self.map_dir, "analysis", "strip.png"))
        self.assertEqual(strip.ndim, 2)
        self.assertGreater(strip.shape[1], 8 * 320)  # 8 frames side by side
        for name, width in (("fig8_cc.png", 960), ("fig9_bubbles.png", 1920)):
            fig = mpimg.imread(os.path.join(self.sweep_dir, name))
            self.assertEqual(fig.shape, (720, width, 3), name)
            self.assertGreater(np.count_nonzero(np.ptp(fig, axis=2) > 0.2), 100, f"{name} has no coloured series")

    # --- the command line -----------------------------------------------------------------------

    def test_module_command_describes_and_plots_a_run(self):
        out = io.StringIO()
        plots = os.path.join(self.tmp, "cli_plots")
        from vibrobed.__main__ import main

        with redirect_stdout(out):
            self.assertEqual(main([self.probe_dir, "--plots", plots]), 0)
        text = out.getvalue()
        self.assertIn("probe monitor: 51 samples, t = 0..0.05 s: height [m]", text)
        self.assertIn("fields fields: 6 snapshots of pattern", text)
        self.assert_png(os.path.join(plots, "probe_monitor.png"))
        r = subprocess.run([sys.executable, "-m", "vibrobed", os.path.join(self.tmp, "nothing")],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn("no such results directory", r.stderr)

    # --- helpers --------------------------------------------------------------------------------

    def assert_png(self, path):
        import matplotlib.image as mpimg

        self.assertTrue(os.path.getsize(path) > 1000, path)
        img = mpimg.imread(path)
        self.assertGreater(img.shape[0], 100)
        self.assertGreater(img.shape[1], 100)

    @staticmethod
    def contains(img, block):
        """Whether `block` appears somewhere in `img` exactly."""
        H, W = img.shape
        h, w = block.shape
        if h > H or w > W:
            return False
        ok = np.ones((H - h + 1, W - w + 1), dtype=bool)
        rng = np.random.default_rng(1)
        for r, c in zip(rng.integers(0, h, 40), rng.integers(0, w, 40)):
            ok &= img[r:r + H - h + 1, c:c + W - w + 1] == block[r, c]
        return any(np.array_equal(img[r:r + h, c:c + w], block) for r, c in zip(*np.nonzero(ok)))


class SimpleYaml(unittest.TestCase):
    """The fallback YAML reader used where PyYAML is missing."""

    def test_block_maps_lists_flow_and_scalars(self):
        text = (
            "# comment\n"
            "run:\n  end_time: 0.050000000000000003\n  output_dir: results  # trailing\n"
            "components:\n  a: {type: x/y, v: [1, 2.5, -3e-05], flag: true, other: false, none: ~}\n"
            "  b:\n    list:\n      - 1\n      - {k: v}\n      - name: n\n        value: 2\n"
            "    quoted: 'it''s'\n    dq: \"a: b\"\n    long: [1,\n           2]\n"
        )
        self.assertEqual(parse_simple_yaml(text), {
            "run": {"end_time": 0.05, "output_dir": "results"},
            "components": {
                "a": {"type": "x/y", "v": [1, 2.5, -3e-05], "flag": True, "other": False, "none": None},
                "b": {"list": [1, {"k": "v"}, {"name": "n", "value": 2}], "quoted": "it's", "dq": "a: b", "long": [1, 2]},
            },
        })
        self.assertEqual(parse_simple_yaml("e: 1.0e6"), {"e": 1.0e6})  # YAML 1.2 reads it as a number, as yaml-cpp

    def test_bad_lines_are_named(self):
        with self.assertRaisesRegex(ValueError, "line 2"):
            parse_simple_yaml("a: 1\njust text\n")
        with self.assertRaisesRegex(ValueError, "line 2: unexpected indentation"):
            parse_simple_yaml("a: 1\n    b: 2\n")


if __name__ == "__main__":
    unittest.main()
