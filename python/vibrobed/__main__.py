"""python3 -m vibrobed DIR [--plots OUT]: what a results (or sweep) directory holds; with
--plots, PNGs of every probe, the last frame and a strip of each frame series (a run), or
Figs. 8 and 9 (a sweep)."""

import argparse
import os
import sys

from . import open_run, open_sweep


def _describe_run(run, out):
    out.write(f"run {run.path}\n")
    if run.attrs.get("vibrobed_version"):
        out.write(f"  vibrobed {run.attrs['vibrobed_version']}, created {run.attrs.get('created', '?')}\n")
    for name, p in sorted(run.probes.items()):
        cols = ", ".join(f"{c} [{p.units.get(c, '')}]" + (f" x{v.shape[1]}" if v.ndim > 1 else "")
                         for c, v in p.columns.items())
        span = f"t = {p.time[0]:g}..{p.time[-1]:g} s" if len(p.time) else "no samples yet"
        out.write(f"  probe {name}: {len(p.time)} samples, {span}: {cols}\n")
    for name, fr in sorted(run.frames.items()):
        x0, x1, z0, z1 = fr.extent_mm
        out.write(f"  frames {name}: {len(fr)} of {fr.nz} x {fr.nx} cells, x {x0:g}..{x1:g} mm, z {z0:g}..{z1:g} mm\n")
    for name, fs in sorted(run.fields.items()):
        out.write(f"  fields {name}: {len(fs)} snapshots of {', '.join(fs.fields)}\n")
    for name, ps in sorted(run.particles.items()):
        n = len(ps[len(ps) - 1]) if len(ps) else 0
        out.write(f"  particles {name}: {len(ps)} snapshots, {n} particles in the last\n")
    if run.pipeline_text is not None:
        components = (run.pipeline or {}).get("components", {}) or {}
        out.write(f"  pipeline: {len(components)} components: "
                  + ", ".join(f"{k} ({v.get('type', '?')})" for k, v in components.items()) + "\n")
    if run.analysis:
        out.write("  analysis: " + ", ".join(f"{k} = {v:g}" for k, v in run.analysis.items()
                                             if isinstance(v, float)) + "\n")


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python3 -m vibrobed", description=__doc__.split("\n\n")[0])
    parser.add_argument("dir", help="a results directory of `vibrobed run`, or the output directory of `vibrobed sweep`")
    parser.add_argument("--plots", metavar="OUT", help="write PNG plots into OUT")
    args = parser.parse_args(argv)
    out = sys.stdout
    try:
        if os.path.exists(os.path.join(args.dir, "sweep.h5")):
            sweep = open_sweep(args.dir)
            out.write(f"sweep {sweep.dir}: {len(sweep)} runs, methods {', '.join(sweep.methods())}\n")
            for i, name in enumerate(sweep.run):
                cc = sweep.columns.get("cc_mean")
                out.write(f"  {name}: {sweep.method[i]}, A = {1e3 * sweep.amplitude[i]:g} mm, {sweep.status[i]}"
                          + (f", CC = {cc[i]:.3f}" if cc is not None else "") + "\n")
            if args.plots:
                from .plot import plot_sweep
                for p in plot_sweep(sweep, args.plots):
                    out.write(f"wrote {p}\n")
            return 0
        run = open_run(args.dir)
        _describe_run(run, out)
        if args.plots:
            from .plot import plot_frame, plot_probe, plot_strip
            os.makedirs(args.plots, exist_ok=True)
            written = []
            for name, p in sorted(run.probes.items()):
                if name in run.frames or len(p.time) == 0:
                    continue
                written.append(os.path.join(args.plots, f"probe_{name.replace('/', '_')}.png"))
                plot_probe(p, path=written[-1])
            for name, fr in sorted(run.frames.items()):
                if len(fr):
                    written.append(os.path.join(args.plots, f"frame_{name}_last.png"))
                    plot_frame(fr, -1, path=written[-1])
                    written.append(os.path.join(args.plots, f"strip_{name}.png"))
                    plot_strip(fr, path=written[-1])
            for p in written:
                out.write(f"wrote {p}\n")
        return 0
    except (OSError, KeyError, ValueError) as e:
        sys.stderr.write(f"error: {e}\n")
        return 2


if __name__ == "__main__":
    sys.exit(main())
