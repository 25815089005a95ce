"""Two runs of one pipeline compared by their probes' time means (issue 13's long-run check).

A coupled run over ranks follows the one-rank run only to rounding at first, then, the flow being
chaotic, its own trajectory: its instantaneous probes drift apart (several per cent in a bubbling
bed after a few tenths of a second) while their statistics must agree. This prints, for each probe
series named, the mean of either run over [t_start, t_end], their relative difference, the
standard deviations, and the largest instantaneous difference relative to the mean; with --rtol it
exits 1 when a mean differs by more than that.

    PYTHONPATH=python python3 -m vibrobed.means RUN_A RUN_B --t-start 0.1 --t-end 0.4 \\
        [--series monitors/bed_height pressure_drop/bed ...] [--rtol 0.01]
"""
import argparse
import sys

import h5py
import numpy as np

DEFAULT_SERIES = ["monitors/bed_height", "pressure_drop/bed", "pressure_drop/distributor"]


def window(run, series, t_start, t_end):
    group, name = series.rsplit("/", 1)
    with h5py.File(run + "/probes.h5", "r") as f:
        t = f[group + "/time"][()]
        v = f[group + "/" + name][()]
    keep = (t >= t_start) & (t <= t_end)
    return t[keep], v[keep]


def compare(run_a, run_b, series, t_start, t_end):
    """One row per series: means, relative difference of the means, standard deviations, and the
    largest instantaneous difference over the mean (where both runs sampled the same times)."""
    rows = []
    for s in series:
        ta, a = window(run_a, s, t_start, t_end)
        tb, b = window(run_b, s, t_start, t_end)
        if len(a) == 0 or len(b) == 0:
            raise ValueError(f"{s}: no samples in [{t_start}, {t_end}] s")
        ma, mb = float(np.mean(a)), float(np.mean(b))
        same_times = len(ta) == len(tb) and np.array_equal(ta, tb)
        spread = float(np.max(np.abs(a - b)) / abs(ma)) if same_times and ma != 0 else float("nan")
        rows.append({"series": s, "mean_a": ma, "mean_b": mb, "rel_diff": (mb - ma) / ma if ma != 0 else float("inf"),
                     "sd_a": float(np.std(a)), "sd_b": float(np.std(b)), "n": len(a), "max_instant": spread})
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m vibrobed.means", description=__doc__.split("\n")[0])
    ap.add_argument("run_a")
    ap.add_argument("run_b")
    ap.add_argument("--t-start", type=float, required=True)
    ap.add_argument("--t-end", type=float, required=True)
    ap.add_argument("--series", nargs="+", default=DEFAULT_SERIES)
    ap.add_argument("--rtol", type=float, default=None)
    a = ap.parse_args(argv)
    try:
        rows = compare(a.run_a, a.run_b, a.series, a.t_start, a.t_end)
    except (OSError, KeyError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    worst = 0.0
    for r in rows:
        print(f"{r['series']}: mean {r['mean_a']:.6g} / {r['mean_b']:.6g} (rel diff {r['rel_diff']:+.3%}), "
              f"sd {r['sd_a']:.3g} / {r['sd_b']:.3g}, {r['n']} samples, largest instantaneous difference "
              f"{r['max_instant']:.2%} of the mean")
        worst = max(worst, abs(r["rel_diff"]))
    if a.rtol is not None and worst > a.rtol:
        print(f"means differ by {worst:.3%} > rtol {a.rtol:.3%}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
