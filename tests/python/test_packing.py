"""Tests of the packing tool (python/vibrobed/packing.py).

- Voidage of a simple cubic lattice of touching spheres: 1 - pi/6 = 0.4764 (the solid fraction
  of the simple cubic packing, pi/6, is the sphere's volume over its pitch cube), for the whole
  section and for a core, on bands that hold whole lattice planes.
- The compact copy holds the same particles to float32 rounding, gives the same voidage to 1e-6,
  and never overwrites a file.
"""

import math
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

from vibrobed import packing


def write_lattice(path, pitch=1e-3, n=(10, 4, 12)):
    import h5py
    i, j, k = np.meshgrid(*(np.arange(m) for m in n), indexing="ij")
    with h5py.File(path, "w") as f:
        f.attrs["units"] = "m"
        f["x"] = ((i.ravel() + 0.5) * pitch)
        f["y"] = ((j.ravel() + 0.5) * pitch)
        f["z"] = ((k.ravel() + 0.5) * pitch)
        f["d"] = np.full(i.size, pitch)
        f["kind"] = np.zeros(i.size, dtype=np.int64)
    return (0.0, n[0] * pitch, 0.0, n[1] * pitch)


class Voidage(unittest.TestCase):
    def test_simple_cubic_lattice(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "lattice.h5")
            box = write_lattice(path)
            p = packing.read(path)
            exact = 1.0 - math.pi / 6.0
            self.assertAlmostEqual(packing.band_voidage(p, box, 0.0, 12e-3), exact, delta=1e-12)
            self.assertAlmostEqual(packing.band_voidage(p, box, 2e-3, 7e-3, core=(2e-3, 1e-3)), exact, delta=1e-12)
            self.assertAlmostEqual(packing.fill_top(p, highest=40), 12e-3, delta=1e-15)  # the top plane: 10 x 4
            with self.assertRaises(ValueError):
                packing.band_voidage(p, box, 0.0, 1e-3, core=(6e-3, 0.0))

    def test_compact_copy(self):
        with tempfile.TemporaryDirectory() as d:
            src, dst = os.path.join(d, "a.h5"), os.path.join(d, "b.h5")
            box = write_lattice(src)
            packing.compact(src, dst)
            a, b = packing.read(src), packing.read(dst)
            for k in "xyzd":
                np.testing.assert_allclose(b[k], a[k], rtol=1e-7, atol=0)
            self.assertAlmostEqual(packing.band_voidage(b, box, 0.0, 12e-3),
                                   packing.band_voidage(a, box, 0.0, 12e-3), delta=1e-6)
            # The command line refuses to overwrite, with a message, exit 2.
            r = subprocess.run([sys.executable, "-m", "vibrobed.packing", "compact", src, dst],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn("error:", r.stderr)


if __name__ == "__main__":
    unittest.main()
