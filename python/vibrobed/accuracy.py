"""Speed against error for whole runs: every run of a sweep against its finest run.

    python3 -m vibrobed.accuracy SWEEP_DIR --reference NAME [--t-start T] [--plot accuracy.png]

For each run in SWEEP_DIR/runs/ (the output of `vibrobed sweep`), reads its wall time from its
run.log (the stepping loop and each component's seconds, from the timing table) and compares
its probes with the reference run's over t >= T:

- the probe series that matter for the paper's questions, where the run has them: the bed and
  distributor pressure drops (probe pressure_drop, spans bed and distributor), the plenum
  pressure (points, bottom.pressure - top.pressure), the bed height (monitors, bed_height). Each gets
  * rms: the rms of the difference at the reference's sampling times over the reference's rms
    fluctuation about its mean (1 = as far apart as two uncorrelated records of the same flow);
  * mean: |mean - mean_ref| / |mean_ref|; sd: |sd - sd_ref| / sd_ref;
- the void-fraction frames (probe frames): the rms of the cell differences over all frames, and
  the rms difference of the time-mean maps;
- CC and bubble statistics from each run's analysis (analysis/analysis.h5, written by the sweep's
  analysis): their differences from the reference's.

A bubbling bed is chaotic: two settings' trajectories part within a fraction of a second, after
which pointwise differences measure chaos, not error, and the rms error saturates near sqrt(2).
The statistics (mean, sd, the time-mean map) are what converge with the settings. Writes
accuracy.csv beside the sweep's table and, with --plot, a PNG of the errors against wall time.
"""

import argparse
import csv
import math
import os
import re
import sys

import numpy as np

from .run import open_run

# (key, probe, column, column subtracted): the plenum pressure is taken against the freeboard's
# top (gauge), so that its relative error is not divided by the atmosphere.
SERIES = [("bed_dp", "pressure_drop", "bed", None), ("distributor_dp", "pressure_drop", "distributor", None),
          ("plenum_p", "points", "bottom.pressure", "top.pressure"), ("bed_height", "monitors", "bed_height", None)]

_TIMING = re.compile(r"^(\S+)\s+(\S+/\S+)\s+(\d+)\s+([0-9.eE+-]+)\s")
_LOOP = re.compile(r"stepping loop ([0-9.eE+-]+) s")


def wall_times(run_dir):
    """{'loop': seconds, component: seconds, ...} from run.log's last timing table."""
    out = {}
    path = os.path.join(run_dir, "run.log")
    if not os.path.exists(path):
        return out
    with open(path, errors="replace") as f:
        lines = f.read().splitlines()
    start = max((i for i, l in enumerate(lines) if l.startswith("Timing breakdown")), default=None)
    if start is None:
        return out
    for line in lines[start + 1:]:
        m = _TIMING.match(line)
        if m:
            out[m.group(1)] = float(m.group(4))
        m = _LOOP.search(line)
        if m:
            out["loop"] = float(m.group(1))
    return out


def _column(run, probe, column, minus=None):
    p = run.probes.get(probe)
    if p is None or column not in p.columns or (minus is not None and minus not in p.columns):
        return None
    v = np.asarray(p[column], dtype=float)
    if minus is not None:
        v = v - np.asarray(p[minus], dtype=float)
    return np.asarray(p.time, dtype=float), v


def series_errors(t, x, t_ref, x_ref, t_start):
    sel = t_ref >= t_start - 1e-12
    tr, xr = t_ref[sel], x_ref[sel]
    keep = (tr >= t[0] - 1e-12) & (tr <= t[-1] + 1e-12)
    tr, xr = tr[keep], xr[keep]
    if len(tr) < 2:
        return None
    xi = np.interp(tr, t, x)
    fluct = float(np.std(xr))
    mean_ref = float(np.mean(xr))
    return {
        "rms": float(np.sqrt(np.mean((xi - xr) ** 2))) / fluct if fluct > 0 else float("nan"),
        "mean": abs(float(np.mean(xi)) - mean_ref) / abs(mean_ref) if mean_ref != 0 else float("nan"),
        "sd": abs(float(np.std(xi)) - fluct) / fluct if fluct > 0 else float("nan"),
    }


def frame_errors(run, ref, t_start, frames="frames"):
    fr, fref = run.frames.get(frames), ref.frames.get(frames)
    if fr is None or fref is None or len(fr) == 0 or len(fref) == 0:
        return None
    tr = np.asarray(fref.time)
    t = np.asarray(fr.time)
    diffs, maps, maps_ref = [], [], []
    for i, ti in enumerate(tr):
        if ti < t_start - 1e-12:
            continue
        j = int(np.argmin(np.abs(t - ti)))
        if abs(t[j] - ti) > 1e-9 or fr[j].shape != fref[i].shape:
            continue
        a, b = np.asarray(fr[j], dtype=float), np.asarray(fref[i], dtype=float)
        diffs.append(np.mean((a - b) ** 2))
        maps.append(a)
        maps_ref.append(b)
    if not diffs:
        return None
    mean_map = np.mean(maps, axis=0) - np.mean(maps_ref, axis=0)
    return {"rms": float(np.sqrt(np.mean(diffs))), "mean_map_rms": float(np.sqrt(np.mean(mean_map ** 2))),
            "frames": len(diffs)}


def compare(sweep_dir, reference, t_start=0.0, frames="frames"):
    runs_dir = os.path.join(sweep_dir, "runs")
    names = sorted(n for n in os.listdir(runs_dir) if os.path.isdir(os.path.join(runs_dir, n)))
    if reference not in names:
        raise ValueError(f"--reference {reference}: no run of that name in {runs_dir} (runs: {', '.join(names)})")
    ref = open_run(os.path.join(runs_dir, reference))
    ref_analysis = ref.analysis or {}
    rows = []
    for name in names:
        d = os.path.join(runs_dir, name)
        run = open_run(d)
        w = wall_times(d)
        row = {"run": name, "wall_s": w.get("loop", float("nan")), "dem_s": w.get("dem", float("nan")),
               "coupling_s": w.get("coupling", float("nan")), "gas_s": w.get("gas", float("nan"))}
        for key, probe, column, minus in SERIES:
            a, b = _column(run, probe, column, minus), _column(ref, probe, column, minus)
            e = series_errors(a[0], a[1], b[0], b[1], t_start) if a is not None and b is not None else None
            for stat in ("rms", "mean", "sd"):
                row[f"{key}_{stat}"] = e[stat] if e else float("nan")
        fe = frame_errors(run, ref, t_start, frames)
        row["eps_rms"] = fe["rms"] if fe else float("nan")
        row["eps_mean_map_rms"] = fe["mean_map_rms"] if fe else float("nan")
        an = run.analysis or {}
        for k in ("cc_mean", "bubble_diameter_mean", "bubble_count"):
            v, r = an.get(k), ref_analysis.get(k)
            row[f"d_{k}"] = (float(v) - float(r)) if isinstance(v, float) and isinstance(r, float) else float("nan")
        rows.append(row)
    return rows


def _fmt(v):
    if isinstance(v, str):
        return v
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "-"
    return f"{v:.3g}"


def write_table(rows, out, csv_path=None):
    cols = ["run", "wall_s", "dem_s", "coupling_s", "gas_s", "bed_dp_mean", "bed_dp_sd", "bed_dp_rms",
            "distributor_dp_mean", "plenum_p_mean", "bed_height_mean", "bed_height_sd", "eps_mean_map_rms", "eps_rms",
            "d_cc_mean", "d_bubble_diameter_mean"]
    out.write("| " + " | ".join(cols) + " |\n|" + "---|" * len(cols) + "\n")
    for r in rows:
        out.write("| " + " | ".join(_fmt(r.get(c, float("nan"))) for c in cols) + " |\n")
    if csv_path:
        keys = list(rows[0].keys())
        with open(csv_path, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=keys)
            w.writeheader()
            for r in rows:
                w.writerow({k: r[k] for k in keys})


def plot(rows, reference, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=110)
    for key, label, marker in (("bed_dp_mean", "bed dp: mean", "o"), ("bed_dp_sd", "bed dp: sd", "s"),
                               ("bed_height_mean", "bed height: mean", "^"),
                               ("eps_mean_map_rms", "time-mean eps map: rms", "D")):
        pts = [(r["wall_s"], r[key], r["run"]) for r in rows
               if r["run"] != reference and math.isfinite(r["wall_s"]) and math.isfinite(r[key]) and r[key] > 0]
        if pts:
            ax.scatter([p[0] for p in pts], [p[1] for p in pts], marker=marker, label=label)
            if key == "bed_dp_mean":
                for x, y, n in pts:
                    ax.annotate(n, (x, y), fontsize=6, xytext=(3, 3), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time of the run's stepping loop (s)")
    ax.set_ylabel(f"error against {reference} (relative; eps: absolute)")
    ax.set_title("speed against error")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m vibrobed.accuracy", description=__doc__.split("\n\n")[0])
    p.add_argument("sweep_dir")
    p.add_argument("--reference", required=True, help="the finest run's name (its results directory in runs/)")
    p.add_argument("--t-start", type=float, default=0.0, help="compare from this time, s")
    p.add_argument("--plot", help="write the errors against wall time as a PNG")
    p.add_argument("--frames", default="frames", help="the void-fraction frame probe (default frames)")
    a = p.parse_args(argv)
    try:
        rows = compare(a.sweep_dir, a.reference, a.t_start, a.frames)
        write_table(rows, sys.stdout, os.path.join(a.sweep_dir, "accuracy.csv"))
        sys.stdout.write(f"wrote {os.path.join(a.sweep_dir, 'accuracy.csv')}\n")
        if a.plot:
            plot(rows, a.reference, a.plot)
            sys.stdout.write(f"wrote {a.plot}\n")
        return 0
    except (OSError, KeyError, ValueError) as e:
        sys.stderr.write(f"error: {e}\n")
        return 2


if __name__ == "__main__":
    sys.exit(main())
