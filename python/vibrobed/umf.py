"""Minimum fluidization of a poured bed through `vibrobed run`: a stepped velocity ramp and its
pressure-drop curve.

    python3 -m vibrobed.umf ramp PIPELINE -o RUN_DIR [--vibrobed build/vibrobed] [--set K=V ...]
    python3 -m vibrobed.umf curve RUN_DIR [--plot umf.png]

`ramp` runs the pipeline once per superficial velocity, each run continuing the last one's state
(`vibrobed run --resume` with the next `components.inlet.superficial_velocity`), as the velocity
steps up in an experiment. Its levels are written to RUN_DIR/umf_levels.json before the first
run, and a ramp that was stopped continues from the level its run reached (the run's own
checkpoints keep the state), so `ramp` can simply be started again.

`curve` reads the bed pressure drop (probe `pressure_drop`, column `bed`) of each level's
averaging window and divides it by the bed's weight per area net of buoyancy, sum m g
(1 - rho_g / rho_p) / A, from the bed's packing file. Umf follows by the usual construction
(Kunii & Levenspiel, Fluidization Engineering, 2nd ed., ch. 3), the same as
tests/verification/umf_fit.hpp: the fixed-bed points (increasing U, below 90 % of the weight)
fitted with Ergun's form dp = a U + b U^2 through the origin, intersected with the plateau (the
mean of the points at U >= 1.4 x 0.22 m/s = 0.30 m/s, the paper's operating point).
"""

import argparse
import json
import math
import os
import subprocess
import sys

from .run import open_run, _open_h5

# Holds as in the pipeline Umf test (tests/verification/test_coupling_pipelines.cpp): a fixed bed
# only needs the gas to settle (~1e-4 s), so 10 ms averaged over the last 5 ms; from 0.25 m/s the
# lifted bed must dilate, so 60 ms averaged over the last 45 ms.
DEFAULT_LEVELS = [(0.05, 0.010, 0.005), (0.10, 0.010, 0.005), (0.15, 0.010, 0.005), (0.20, 0.010, 0.005),
                  (0.25, 0.060, 0.045), (0.30, 0.060, 0.045), (0.35, 0.060, 0.045)]
PLATEAU_FROM = 0.30 - 1e-12
R_GAS = 8.314462618


def levels_with_times(levels):
    """[(U, hold, average)] -> [{U, end, average_from}] on one time axis from t = 0."""
    out, t = [], 0.0
    for u, hold, average in levels:
        out.append({"U": u, "end": round(t + hold, 9), "average_from": round(t + hold - average, 9)})
        t += hold
    return out


def _last_time(run_dir):
    """The time the run in RUN_DIR reached: its latest checkpoint, or 0 when it has none."""
    ck = os.path.join(run_dir, "checkpoints")
    if not os.path.isdir(ck):
        return 0.0
    best = 0.0
    for name in os.listdir(ck):
        if name.endswith(".h5"):
            try:
                with _open_h5(os.path.join(ck, name)) as f:
                    s = f["__scheduler__"]
                    best = max(best, float(s["tick"][()]) * float(s["base_dt"][()]))
            except (OSError, KeyError):
                continue
    return best


def ramp(pipeline, run_dir, levels=DEFAULT_LEVELS, vibrobed="build/vibrobed", sets=(), out=sys.stdout, run_output=None):
    """Runs the levels not yet reached; returns the plan. The pipeline must write checkpoints
    (vibrobed writes one at the end of every run), since each level continues from the last.
    run_output: where the runs' own output goes (a file object; default the terminal)."""
    plan = levels_with_times(levels)
    levels_file = os.path.join(run_dir, "umf_levels.json")
    started = os.path.exists(os.path.join(run_dir, "pipeline.yaml"))
    if os.path.exists(levels_file):
        with open(levels_file) as f:
            plan = json.load(f)["levels"]
    elif started and _last_time(run_dir) == 0.0:
        raise ValueError(f"{run_dir} holds a run with no checkpoint and no umf_levels.json: "
                         "not a ramp to continue (remove it, or choose another -o)")
    for i, level in enumerate(plan):
        if started and _last_time(run_dir) >= level["end"] - 1e-9:
            continue
        args = [vibrobed, "run"] + ([pipeline, "-o", run_dir] if not started else ["--resume", run_dir])
        args += ["--set", f"components.inlet.superficial_velocity={level['U']}", "--set", f"run.end_time={level['end']}"]
        for s in sets:
            args += ["--set", s]
        out.write(f"[umf] level {i + 1}/{len(plan)}: U = {level['U']} m/s to t = {level['end']} s\n")
        out.flush()
        rc = subprocess.call(args, stdout=run_output, stderr=subprocess.STDOUT if run_output else None)
        if rc != 0:
            raise RuntimeError(f"{' '.join(args)} exited {rc}")
        if not os.path.exists(levels_file):
            with open(levels_file, "w") as f:
                json.dump({"pipeline": os.path.abspath(pipeline), "levels": plan}, f, indent=1)
        started = True
    return plan


def bed_weight_per_area(run):
    """sum m g (1 - rho_g/rho_p) / A from the run's pipeline: its bed packing, material and box."""
    import numpy as np
    c = run.pipeline["components"]
    bed = c["bed"]
    dem = c["dem"]
    rho_p = float(dem["materials"][bed["material"]]["density"])
    from .packing import read
    d = read(bed["file"])["d"]
    gas = c.get("gas", {})
    rho_g = float(gas.get("outlet_pressure", 101325.0)) * float(gas.get("molar_mass", 0.029)) / (
        R_GAS * float(gas.get("temperature", 293.15)))
    g = abs(float(c.get("gravity", {}).get("acceleration", [0.0, 0.0, -9.81])[2]))
    box = c["box"]
    area = (box["x"][1] - box["x"][0]) * (box["y"][1] - box["y"][0])
    mass = rho_p * math.pi / 6.0 * float(np.sum(d ** 3))
    return mass * g * (1.0 - rho_g / rho_p) / area, len(d)


def fit_umf(us, dps, weight):
    """Ergun's fixed-bed branch dp = a U + b U^2 meets the plateau (as tests/verification/umf_fit.hpp)."""
    plateau = [p for u, p in zip(us, dps) if u >= PLATEAU_FROM]
    fit = {"plateau": sum(plateau) / len(plateau) if plateau else float("nan"), "plateau_points": len(plateau)}
    s22 = s23 = s33 = s2p = s3p = 0.0
    n = 0
    for u, p in zip(us, dps):
        if p > 0.90 * weight:
            break
        s22, s23, s33 = s22 + u * u, s23 + u ** 3, s33 + u ** 4
        s2p, s3p = s2p + u * p, s3p + u * u * p
        n += 1
    fit["fixed_points"] = n
    if n < 2 or not plateau:
        fit.update(a=float("nan"), b=float("nan"), umf=float("nan"))
        return fit
    det = s22 * s33 - s23 * s23
    a = (s2p * s33 - s3p * s23) / det
    b = (s22 * s3p - s23 * s2p) / det
    P = fit["plateau"]
    fit.update(a=a, b=b, umf=(-a + math.sqrt(a * a + 4 * b * P)) / (2 * b) if b != 0 else P / a)
    return fit


def curve(run_dir, plot=None, probe="pressure_drop", column="bed", out=sys.stdout):
    import numpy as np
    with open(os.path.join(run_dir, "umf_levels.json")) as f:
        plan = json.load(f)["levels"]
    run = open_run(run_dir)
    weight, n = bed_weight_per_area(run)
    series = run.probes[probe]
    t, dp = np.asarray(series.time), np.asarray(series[column])
    rows = []
    for level in plan:
        sel = (t > level["average_from"] + 1e-9) & (t < level["end"] + 1e-9)
        if not sel.any():
            continue
        rows.append((level["U"], float(dp[sel].mean()), float(dp[sel].std())))
    out.write(f"bed: {n} particles, weight per area net of buoyancy {weight:.2f} Pa\n")
    out.write("U (m/s) | bed dp (Pa) | sd (Pa) | dp / weight\n")
    for u, m, s in rows:
        out.write(f"{u:.3f} | {m:.2f} | {s:.2f} | {m / weight:.3f}\n")
    fit = fit_umf([r[0] for r in rows], [r[1] for r in rows], weight)
    out.write(f"fixed-bed fit on {fit['fixed_points']} points: dp = {fit['a']:.1f} U + {fit['b']:.1f} U^2; "
              f"plateau {fit['plateau']:.2f} Pa = {fit['plateau'] / weight:.3f} of the weight "
              f"({fit['plateau_points']} points); Umf = {fit['umf']:.4f} m/s (paper 0.22)\n")
    if plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(5.0, 3.6), dpi=110)
        u = np.array([r[0] for r in rows])
        ax.errorbar(u, [r[1] / weight for r in rows], yerr=[r[2] / weight for r in rows], fmt="o", label="vibrobed run")
        uu = np.linspace(0.0, fit["umf"] if math.isfinite(fit["umf"]) else u.max(), 50)
        ax.plot(uu, (fit["a"] * uu + fit["b"] * uu ** 2) / weight, "-", label="Ergun fit (fixed bed)")
        ax.axhline(1.0, color="k", lw=0.8, ls="--", label="bed weight")
        ax.axvline(0.22, color="tab:red", lw=0.8, ls=":", label="paper Umf 0.22 m/s")
        ax.set_xlabel("superficial velocity U (m/s)")
        ax.set_ylabel("bed pressure drop / weight per area")
        ax.set_title(f"Umf = {fit['umf']:.3f} m/s")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(plot)
        plt.close(fig)
        out.write(f"wrote {plot}\n")
    return rows, weight, fit


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m vibrobed.umf", description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("ramp", help="run the stepped velocity ramp (continues a stopped one)")
    r.add_argument("pipeline")
    r.add_argument("-o", "--output", required=True, help="the run's results directory")
    r.add_argument("--vibrobed", default="build/vibrobed")
    r.add_argument("--set", action="append", default=[], help="extra --set for every level")
    r.add_argument("--levels", help="U:hold:average,... (m/s, s, s); default the pipeline test's seven levels")
    c = sub.add_parser("curve", help="the pressure-drop curve and Umf of a ramp")
    c.add_argument("dir")
    c.add_argument("--plot", help="write the curve as a PNG")
    c.add_argument("--probe", default="pressure_drop", help="the pressure-drop probe (default pressure_drop)")
    c.add_argument("--column", default="bed", help="its span over the bed (default bed)")
    a = p.parse_args(argv)
    try:
        if a.command == "ramp":
            levels = DEFAULT_LEVELS
            if a.levels:
                levels = [tuple(float(v) for v in item.split(":")) for item in a.levels.split(",")]
                if any(len(l) != 3 or l[2] > l[1] or l[1] <= 0 for l in levels):
                    raise ValueError("--levels: each item is U:hold:average with 0 < average <= hold")
            ramp(a.pipeline, a.output, levels, a.vibrobed, a.set)
        else:
            curve(a.dir, a.plot, a.probe, a.column)
        return 0
    except (OSError, KeyError, ValueError, RuntimeError) as e:
        sys.stderr.write(f"error: {e}\n")
        return 2


if __name__ == "__main__":
    sys.exit(main())
