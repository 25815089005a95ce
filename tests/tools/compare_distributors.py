#!/usr/bin/env python3
"""Compare runs of one scene that differ in how the distributor is modelled (README "The
distributor as a porous zone"): the pressure-drop spans of probe/pressure_drop, the plenum
pressure of the point monitor `bottom`, the depth-averaged void-fraction frames and the wall
time, of each run against the first (the reference).

    python3 tests/tools/compare_distributors.py REF_DIR RUN_DIR [RUN_DIR ...] [--t-start 0.1]
"""
import argparse
import re
import sys

import h5py
import numpy as np


def load(run):
    with h5py.File(f"{run}/probes.h5", "r") as f:
        out = {"dp_time": f["pressure_drop/time"][:],
               "spans": {k: f["pressure_drop"][k][:] for k in f["pressure_drop"] if k != "time"},
               "bottom_time": f["points/time"][:], "bottom": f["points/bottom.pressure"][:],
               "frame_time": f["frames/time"][:]}
        a = f["frames"].attrs
        nz, nx = int(a["nz"]), int(a["nx"])
        out["frames"] = f["frames/void_fraction"][:].reshape(-1, nz, nx)
        out["frame_z"] = float(a["z0"]) + (np.arange(nz) + 0.5) * float(a["dz"])
    log = open(f"{run}/run.log").read()
    m = re.findall(r"stepping loop ([0-9.]+) s", log)
    out["wall"] = float(m[-1]) if m else float("nan")
    # Seconds per component, from the timing table.
    out["timing"] = {c: float(t) for c, t in re.findall(r"^(\S+)\s+\S+/\S+\s+\d+\s+([0-9.]+)", log, re.M)}
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--t-start", type=float, default=0.1, help="s: means and rms over t >= this")
    ap.add_argument("--z-min", type=float, default=0.0, help="m: frame rows with centres above this only")
    a = ap.parse_args()
    ref = load(a.runs[0])
    print(f"reference {a.runs[0]}: wall time {ref['wall']:.1f} s")
    for name in a.runs[1:]:
        r = load(name)
        print(f"\n{name} against {a.runs[0]} (t >= {a.t_start} s)")
        n = min(len(ref["dp_time"]), len(r["dp_time"]))
        sel = ref["dp_time"][:n] >= a.t_start
        for k, v in ref["spans"].items():
            x, y = v[:n][sel], r["spans"][k][:n][sel]
            print(f"  dp {k:12s} mean {np.mean(y):9.2f} Pa vs {np.mean(x):9.2f} Pa ({100*(np.mean(y)/np.mean(x)-1):+.2f} %), "
                  f"rms of the difference {np.sqrt(np.mean((y-x)**2)):8.2f} Pa ({100*np.sqrt(np.mean((y-x)**2))/np.mean(x):.1f} % of the mean)")
        n = min(len(ref["bottom_time"]), len(r["bottom_time"]))
        sel = ref["bottom_time"][:n] >= a.t_start
        x, y = ref["bottom"][:n][sel] - 101325.0, r["bottom"][:n][sel] - 101325.0
        print(f"  plenum p - p_out mean {np.mean(y):9.2f} Pa vs {np.mean(x):9.2f} Pa ({100*(np.mean(y)/np.mean(x)-1):+.2f} %), "
              f"rms of the difference {np.sqrt(np.mean((y-x)**2)):8.2f} Pa")
        n = min(len(ref["frame_time"]), len(r["frame_time"]))
        sel = ref["frame_time"][:n] >= a.t_start
        fx, fy = ref["frames"][:n][sel], r["frames"][:n][sel]
        rows = ref["frame_z"] >= a.z_min
        d = (fy - fx)[:, rows, :]
        print(f"  void fraction frames ({len(fx)}, rows z >= {a.z_min} m): rms difference per frame "
              f"{np.sqrt(np.mean(d**2)):.4f}, of the time-mean maps {np.sqrt(np.mean(np.mean(d, axis=0)**2)):.4f}")
        prof_x, prof_y = fx.mean(axis=(0, 2)), fy.mean(axis=(0, 2))
        print("  time- and width-mean void fraction by row, z mm: this run / reference")
        print("   " + " ".join(f"{1e3*z:5.0f}" for z in ref["frame_z"][:8]))
        print("   " + " ".join(f"{v:5.3f}" for v in prof_y[:8]))
        print("   " + " ".join(f"{v:5.3f}" for v in prof_x[:8]))
        print(f"  wall time {r['wall']:.1f} s vs {ref['wall']:.1f} s: {ref['wall']/r['wall']:.2f} x")
        for c in sorted(set(ref["timing"]) | set(r["timing"])):
            print(f"    {c:14s} {r['timing'].get(c, 0.0):8.2f} s vs {ref['timing'].get(c, 0.0):8.2f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
