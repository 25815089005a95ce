"""Packing files (the particle files `particles/group` reads: datasets x, y, z, d and kind).

  python3 -m vibrobed.packing voidage FILE --box X0 X1 Y0 Y1 [--bands Z0:Z1,...] [--core DX DY]
      the voidage of horizontal bands of a packing: 1 - (solid volume of the particles whose
      centres lie in the band) / (band volume), over the whole box section and over a core
      that keeps DX and DY away from the side walls (where a wall loosens the packing); and the
      top of the fill (the mean of z + d/2 over the 200 highest particles).
  python3 -m vibrobed.packing compact IN OUT
      a copy for committing to the repository: positions and diameters as float32 (7.5 nm at
      0.1 m, against contact overlaps of about a micrometre), gzip level 9.

Counting centres in a band is exact for the solid volume of a band far from its edges only in
the mean: a sphere cut by the band's edge is counted whole or not at all, so bands should be
many diameters tall (the error is about d / band height of the band's solid, and averages out
over random positions).
"""

import argparse
import math
import sys

import numpy as np


def read(path):
    """x, y, z, d (m) of a particle file as particles/group reads it: HDF5 datasets, or a CSV
    file with a header row naming the columns (lines starting with # are comments)."""
    names = ("x", "y", "z", "d")
    if path.endswith(".h5"):
        from .run import _open_h5
        with _open_h5(path) as f:
            missing = [k for k in names if k not in f]
            if missing:
                raise ValueError(f"{path}: not a packing file: no dataset {', '.join(missing)} "
                                 "(a packing holds x, y, z and d in m)")
            return {k: np.asarray(f[k][()], dtype=float) for k in names}
    import csv
    with open(path) as f:
        rows = [r for r in csv.reader(f) if r and not r[0].lstrip().startswith("#")]
    header = [h.strip() for h in rows[0]] if rows else []
    missing = [k for k in names if k not in header]
    if missing:
        raise ValueError(f"{path}: not a packing file: no column {', '.join(missing)} in its header")
    return {k: np.array([float(r[header.index(k)]) for r in rows[1:]]) for k in names}


def fill_top(p, highest=200):
    top = np.sort(p["z"] + 0.5 * p["d"])
    return float(top[-min(highest, len(top)):].mean())


def band_voidage(p, box, z0, z1, core=(0.0, 0.0)):
    """1 - solid / volume for the centres in [z0, z1) within the box section shrunk by core."""
    x0, x1, y0, y1 = box
    cx, cy = core
    x0, x1, y0, y1 = x0 + cx, x1 - cx, y0 + cy, y1 - cy
    if not (x1 > x0 and y1 > y0 and z1 > z0):
        raise ValueError(f"empty band: x {x0:g}..{x1:g}, y {y0:g}..{y1:g}, z {z0:g}..{z1:g} m")
    x, y, z, d = p["x"], p["y"], p["z"], p["d"]
    m = (z >= z0) & (z < z1) & (x >= x0) & (x < x1) & (y >= y0) & (y < y1)
    solid = math.pi / 6.0 * float(np.sum(d[m] ** 3))
    return 1.0 - solid / ((x1 - x0) * (y1 - y0) * (z1 - z0))


def compact(src, dst):
    import h5py
    with h5py.File(src, "r") as f, h5py.File(dst, "w-") as g:
        for k, v in f.attrs.items():
            g.attrs[k] = v
        for k in f:
            data = f[k][()]
            if data.dtype.kind == "f":
                data = data.astype(np.float32)
            chunk = (min(len(data), 4167),) if data.ndim == 1 and len(data) else None
            g.create_dataset(k, data=data, compression="gzip", compression_opts=9, chunks=chunk)


def _bands(text):
    out = []
    for item in text.split(","):
        lo, hi = item.split(":")
        out.append((float(lo), float(hi)))
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python3 -m vibrobed.packing", description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    v = sub.add_parser("voidage", help="voidage of horizontal bands, whole section and core")
    v.add_argument("file")
    v.add_argument("--box", type=float, nargs=4, required=True, metavar=("X0", "X1", "Y0", "Y1"),
                   help="the box's section, m")
    v.add_argument("--bands", help="Z0:Z1,... in m (default: the fill from its lowest centre to 3 mm under its top)")
    v.add_argument("--core", type=float, nargs=2, default=(0.01, 0.001), metavar=("DX", "DY"),
                   help="the core's distance from the side walls, m (default 0.01 0.001)")
    c = sub.add_parser("compact", help="float32, gzip-9 copy for committing")
    c.add_argument("src")
    c.add_argument("dst")
    args = parser.parse_args(argv)
    try:
        if args.command == "compact":
            compact(args.src, args.dst)
            print(f"wrote {args.dst}")
            return 0
        p = read(args.file)
        top = fill_top(p)
        bands = _bands(args.bands) if args.bands else [(float(p["z"].min()), top - 3e-3)]
        print(f"{args.file}: {len(p['d'])} particles, top of the fill {1e3 * top:.1f} mm")
        for z0, z1 in bands:
            print(f"  z {1e3 * z0:.1f}-{1e3 * z1:.1f} mm: voidage {band_voidage(p, args.box, z0, z1):.3f}, "
                  f"core {band_voidage(p, args.box, z0, z1, args.core):.3f}")
        return 0
    except (OSError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
