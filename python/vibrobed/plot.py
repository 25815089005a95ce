"""Plots of vibrobed results with matplotlib: probe series, void-fraction frames (axes in mm,
colour bar, time) and strips of them, and the sweep's Figs. 8 and 9.

Every function draws on a matplotlib Figure of its own (no pyplot, no global backend: it works
headless and leaves an interactive session alone), returns it and, given `path`, saves it
(PNG at 150 dpi unless the name says otherwise)."""

import os

import numpy as np
from matplotlib.figure import Figure

from .run import Frames, Probe, Run, Sweep, open_sweep

EPS_MIN = 0.37  # shown black, as the C++ pictures (densest packing the solver allows)


def time_label(t):
    """'t = 0.12 s', as on the C++ frames."""
    return f"t = {round(float(t), 9):.9g} s"


def _save(fig, path):
    if path is not None:
        fig.savefig(os.fspath(path), dpi=150)
    return fig


def _frames_of(source, name=None):
    if isinstance(source, Frames):
        return source
    if isinstance(source, Run):
        if not source.frames:
            raise ValueError(f"{source.path}: no probe/void_fraction_map frames in this run")
        if name is None:
            name = sorted(source.frames)[0]
        if name not in source.frames:
            raise KeyError(f"{source.path}: no frames {name!r} (frames: {', '.join(sorted(source.frames))})")
        return source.frames[name]
    raise TypeError(f"expected a Run or Frames, got {type(source).__name__}")


def plot_probe(source, name=None, columns=None, path=None):
    """Each column of a probe against time, one panel per column, labelled with its units; a
    multi-valued column gets one line per component. `source` is a Probe, or a Run with `name`."""
    if isinstance(source, Run):
        if name not in source.probes:
            raise KeyError(f"{source.path}: no probe {name!r} (probes: {', '.join(sorted(source.probes))})")
        probe = source.probes[name]
    elif isinstance(source, Probe):
        probe = source
    else:
        raise TypeError(f"expected a Run or Probe, got {type(source).__name__}")
    columns = list(probe.columns) if columns is None else list(columns)
    for c in columns:
        probe[c]  # a clear KeyError for a column the probe lacks
    fig = Figure(figsize=(7, 1.0 + 2.2 * len(columns)), layout="constrained")
    axes = fig.subplots(len(columns), 1, sharex=True, squeeze=False)[:, 0]
    for ax, c in zip(axes, columns):
        values = probe[c]
        if values.ndim == 1:
            ax.plot(probe.time, values, label=c)
        else:
            for j in range(values.shape[1]):
                ax.plot(probe.time, values[:, j], label=f"{c}[{j}]")
            ax.legend(fontsize="small")
        units = probe.units.get(c, "")
        ax.set_ylabel(f"{c}, {units}" if units else c)
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("t, s")
    axes[0].set_title(probe.name)
    return _save(fig, path)


def _draw_frame(ax, frames, index, eps_min):
    image = ax.imshow(frames[index], origin="lower", extent=frames.extent_mm, cmap="gray", vmin=eps_min, vmax=1.0,
                      interpolation="nearest", aspect="equal")
    ax.set_title(time_label(frames.time[index]))
    ax.set_xlabel("x, mm")
    return image


def _panel_size(frames, width, max_height):
    """(width, height) in inches of one frame's axes, the shape of its cells."""
    x0, x1, z0, z1 = frames.extent_mm
    ratio = (z1 - z0) / (x1 - x0)
    if width * ratio > max_height:
        width = max_height / ratio
    return width, width * ratio


def plot_frame(source, index=-1, name=None, eps_min=EPS_MIN, path=None):
    """One depth-averaged void fraction frame: bubbles bright, z up, axes in mm, a colour bar
    from eps_min (black) to 1 (white), the time as title. `source` is a Run or Frames."""
    frames = _frames_of(source, name)
    if len(frames) == 0:
        raise IndexError(f"frames {frames.name!r} are empty")
    # The figure takes the frame's shape, so the colour bar is as tall as the frame.
    w, h = _panel_size(frames, 3.6, 6.0)
    fig = Figure(figsize=(w + 1.9, h + 1.2), layout="constrained")
    ax = fig.subplots()
    image = _draw_frame(ax, frames, index, eps_min)
    ax.set_ylabel("z, mm")
    fig.colorbar(image, ax=ax, label="void fraction")
    return _save(fig, path)


def plot_strip(source, times=None, count=8, name=None, eps_min=EPS_MIN, path=None):
    """Frames side by side, like the paper's Figs. 3-7: the frames nearest `times`, or `count`
    frames spread over the series; one shared colour bar."""
    frames = _frames_of(source, name)
    if len(frames) == 0:
        raise IndexError(f"frames {frames.name!r} are empty")
    if times is None:
        indices = sorted(set(np.linspace(0, len(frames) - 1, min(count, len(frames))).round().astype(int)))
    else:
        indices = [frames.nearest(t) for t in times]
    w, h = _panel_size(frames, 1.8, 4.5)
    fig = Figure(figsize=(1.9 + (w + 0.3) * len(indices), h + 1.2), layout="constrained")
    axes = fig.subplots(1, len(indices), sharey=True, squeeze=False)[0]
    for n, (ax, i) in enumerate(zip(axes, indices)):
        image = _draw_frame(ax, frames, i, eps_min)
        if n == 0:
            ax.set_ylabel("z, mm")
    fig.colorbar(image, ax=list(axes), label="void fraction")
    return _save(fig, path)


def _sweep_of(source):
    return source if isinstance(source, Sweep) else open_sweep(source)


def _plot_series(ax, series, title, ylabel):
    markers = "osD^"
    any_point = False
    for k, (method, (x, y, e)) in enumerate(series.items()):
        ok = np.isfinite(x) & np.isfinite(y)
        any_point |= bool(ok.any())
        err = np.where(np.isfinite(e[ok]), e[ok], 0.0)
        ax.errorbar(x[ok], y[ok], yerr=err, marker=markers[k % 4], capsize=4, label=method)
    if not any_point:
        ax.text(0.5, 0.5, "no data in any run", transform=ax.transAxes, ha="center", color="0.5")
    ax.set_title(title)
    ax.set_xlabel("shaker amplitude A, mm")
    ax.set_ylabel(ylabel)
    ax.set_xlim(left=0.0)  # amplitudes from zero, as the paper's figures
    ax.grid(True, alpha=0.3)
    if series:
        ax.legend(fontsize="small")


def plot_fig8(source, path=None):
    """CC against shaker amplitude, one line per method, error bars the sample std of the
    segment means (the paper's Fig. 8). `source` is a Sweep or a sweep's output directory."""
    sweep = _sweep_of(source)
    fig = Figure(figsize=(6, 4.5), layout="constrained")
    _plot_series(fig.subplots(), sweep.series("cc_mean", "cc_std"), "CC against amplitude (cf. paper Fig. 8)",
                 "CC (mean +- std of segment means)")
    return _save(fig, path)


def plot_fig9(source, path=None):
    """Bubble diameter and spacing in a row against amplitude, one line per method (the paper's
    Fig. 9), in mm."""
    sweep = _sweep_of(source)
    fig = Figure(figsize=(11, 4.5), layout="constrained")
    left, right = fig.subplots(1, 2)
    _plot_series(left, sweep.series("diameter_mean", "diameter_std", 1e3), "Bubble diameter (cf. paper Fig. 9)",
                 "equivalent diameter, mm (mean +- std)")
    _plot_series(right, sweep.series("spacing_mean", "spacing_std", 1e3), "Bubble spacing in a row (cf. paper Fig. 9)",
                 "horizontal spacing, mm (mean +- std)")
    return _save(fig, path)


def plot_sweep(source, out_dir=None):
    """Figs. 8 and 9 as PNG into `out_dir` (default: <sweep>/python, beside the C++ figures);
    returns the paths written."""
    sweep = _sweep_of(source)
    out_dir = os.path.join(sweep.dir, "python") if out_dir is None else os.fspath(out_dir)
    os.makedirs(out_dir, exist_ok=True)
    paths = [os.path.join(out_dir, "fig8_cc.png"), os.path.join(out_dir, "fig9_bubbles.png")]
    plot_fig8(sweep, paths[0])
    plot_fig9(sweep, paths[1])
    return paths
