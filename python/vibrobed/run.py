"""Readers for a results directory of `vibrobed run` and the table of `vibrobed sweep`.

Everything small (probe series, frames, the pipeline) is read when the run is opened and the
files are closed again; snapshots (fields, particles) are read one at a time on access. Files
are opened read-only without HDF5's file lock, so a run that is still writing can be read and a
reader never stops the writer.
"""

import os
import re
import time
import warnings
from collections.abc import Mapping, Sequence

import h5py
import numpy as np

_SNAPSHOT = re.compile(r"^snapshot_(\d+)$")


def _open_h5(path):
    def open_file(**kw):
        try:
            return h5py.File(path, "r", locking=False, **kw)
        except TypeError:  # h5py before 3.5 has no `locking`; HDF5_USE_FILE_LOCKING=FALSE does the same
            return h5py.File(path, "r", **kw)

    try:
        return open_file()
    except OSError as first:
        # A file a writer holds open in SWMR mode opens only as an SWMR reader.
        try:
            return open_file(swmr=True)
        except OSError:
            raise first from None


# What HDF5 raises when it reads a file in the middle of another process's write.
_TRANSIENT = (OSError, KeyError, RuntimeError)


def _retry(read, attempts=8, delay=0.05):
    """read(), tried again a few times when it meets a file in the middle of a write: between two
    of the writer's flushes the file is whole again."""
    for n in range(attempts):
        try:
            return read()
        except _TRANSIENT:
            if n == attempts - 1:
                raise
            time.sleep(delay * (n + 1))


def _text(value):
    """An HDF5 string (attribute or dataset element) as str."""
    if isinstance(value, bytes):
        return value.decode("utf-8")
    if isinstance(value, np.ndarray) and value.shape == ():
        return _text(value[()])
    return str(value)


def _attrs(obj):
    out = {}
    for key, value in obj.attrs.items():
        if isinstance(value, (bytes, str)):
            out[key] = _text(value)
        elif isinstance(value, np.ndarray) and value.shape == (1,):
            out[key] = value[0].item() if hasattr(value[0], "item") else value[0]
        elif isinstance(value, np.generic):
            out[key] = value.item()
        else:
            out[key] = value
    return out


# ---------------------------------------------------------------------------------------------
# The resolved pipeline


def parse_pipeline(text):
    """The resolved pipeline (YAML text) as nested dicts and lists.

    Uses PyYAML (Debian's python3-yaml) where it is installed; otherwise a small reader of the
    block style vibrobed writes (maps by indentation, flow lists, plain and quoted scalars)."""
    try:
        import yaml
    except ImportError:
        return parse_simple_yaml(text)
    return yaml.load(text, Loader=_yaml_loader(yaml))


_LOADER = None


def _yaml_loader(yaml):
    """PyYAML's safe loader reading numbers as vibrobed (yaml-cpp, YAML 1.2) does: PyYAML follows
    YAML 1.1, where 1.0e6 and 1e+20 are strings."""
    global _LOADER
    if _LOADER is None:
        class Loader(yaml.SafeLoader):
            pass

        Loader.add_implicit_resolver("tag:yaml.org,2002:float",
                                     re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$"), list("-+0123456789."))
        _LOADER = Loader
    return _LOADER


def _scalar(token):
    t = token.strip()
    if len(t) >= 2 and t[0] == t[-1] and t[0] in "\"'":
        body = t[1:-1]
        return body.replace("''", "'") if t[0] == "'" else bytes(body, "utf-8").decode("unicode_escape")
    if t in ("", "~", "null", "Null", "NULL"):
        return None
    if t in ("true", "True", "TRUE"):
        return True
    if t in ("false", "False", "FALSE"):
        return False
    if re.fullmatch(r"[-+]?\d+", t):
        return int(t)
    if re.fullmatch(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?", t):
        return float(t)
    if t in (".inf", "+.inf", ".Inf"):
        return float("inf")
    if t in ("-.inf", "-.Inf"):
        return float("-inf")
    if t in (".nan", ".NaN"):
        return float("nan")
    return t


def _split_flow(body):
    """Items of a flow collection body at nesting depth 0 (commas inside [], {} or quotes kept)."""
    items, depth, quote, cur = [], 0, None, ""
    for ch in body:
        if quote:
            cur += ch
            if ch == quote:
                quote = None
        elif ch in "\"'":
            quote = ch
            cur += ch
        elif ch in "[{":
            depth += 1
            cur += ch
        elif ch in "]}":
            depth -= 1
            cur += ch
        elif ch == "," and depth == 0:
            items.append(cur)
            cur = ""
        else:
            cur += ch
    if cur.strip():
        items.append(cur)
    return items


def _flow(token):
    t = token.strip()
    if t.startswith("[") and t.endswith("]"):
        return [_flow(item) for item in _split_flow(t[1:-1])]
    if t.startswith("{") and t.endswith("}"):
        out = {}
        for item in _split_flow(t[1:-1]):
            key, _, value = item.partition(":")
            out[_scalar(key)] = _flow(value)
        return out
    return _scalar(t)


def _flow_depth_change(line):
    depth, quote = 0, None
    for ch in line:
        if quote:
            quote = None if ch == quote else quote
        elif ch in "\"'":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
    return depth


def _strip_comment(line):
    quote = None
    for n, ch in enumerate(line):
        if quote:
            if ch == quote:
                quote = None
        elif ch in "\"'":
            quote = ch
        elif ch == "#" and (n == 0 or line[n - 1] in " \t"):
            return line[:n].rstrip()
    return line.rstrip()


def parse_simple_yaml(text):
    """The subset of YAML in vibrobed's resolved pipelines: nested block maps, block lists
    ("- item"), flow lists and maps, scalars. Raises ValueError naming the line otherwise."""
    lines, open_flow = [], 0
    for number, raw in enumerate(text.splitlines(), 1):
        line = _strip_comment(raw)
        if not line.strip() or line.strip() == "---":
            continue
        if open_flow > 0:  # a flow collection continued from the line before
            lines[-1] = (lines[-1][0], lines[-1][1], lines[-1][2] + " " + line.strip())
        else:
            lines.append((number, len(line) - len(line.lstrip(" ")), line.strip()))
        open_flow += _flow_depth_change(line)

    def block(i, indent):
        """Parses the block starting at lines[i] (indentation `indent`); returns (value, next i)."""
        if lines[i][2].startswith("- ") or lines[i][2] == "-":
            out = []
            while i < len(lines) and lines[i][1] == indent and (lines[i][2].startswith("- ") or lines[i][2] == "-"):
                number, _, content = lines[i]
                rest = content[1:].strip()
                if not rest:
                    value, i = block(i + 1, lines[i + 1][1])
                elif re.match(r"^[^\[{\"'][^:]*:( |$)", rest):
                    # "- key: value" opens a map indented as the key
                    lines[i] = (number, indent + 2, rest)
                    value, i = block(i, indent + 2)
                else:
                    value, i = _flow(rest), i + 1
                out.append(value)
            return out, i
        out = {}
        while i < len(lines) and lines[i][1] == indent:
            number, _, content = lines[i]
            m = re.match(r"^(\"[^\"]*\"|'[^']*'|[^:]+?):(?: (.*)|$)", content)
            if not m:
                raise ValueError(f"pipeline line {number}: expected 'key: value', got {content!r}")
            key, rest = _scalar(m.group(1)), (m.group(2) or "").strip()
            if rest:
                out[key], i = _flow(rest), i + 1
            elif i + 1 < len(lines) and (lines[i + 1][1] > indent or
                                         (lines[i + 1][1] == indent and lines[i + 1][2].startswith("-"))):
                out[key], i = block(i + 1, lines[i + 1][1])
            else:
                out[key], i = None, i + 1
        if i < len(lines) and lines[i][1] > indent:
            raise ValueError(f"pipeline line {lines[i][0]}: unexpected indentation")
        return out, i

    if not lines:
        return None
    value, i = block(0, lines[0][1])
    if i != len(lines):
        raise ValueError(f"pipeline line {lines[i][0]}: unexpected indentation")
    return value


# ---------------------------------------------------------------------------------------------
# Time series (probes.h5)


class Probe(Mapping):
    """One time-series probe of probes.h5: `time` (s) and a numpy array per column (one row per
    sample; a multi-valued column is (rows, width)), with `units[column]` and the group's
    attributes in `attrs`. Indexing by column name gives the array."""

    def __init__(self, name, time, columns, units, attrs):
        self.name, self.time, self.columns, self.units, self.attrs = name, time, columns, units, attrs

    def __getitem__(self, column):
        try:
            return self.columns[column]
        except KeyError:
            raise KeyError(f"probe {self.name!r} has no column {column!r} (columns: {', '.join(self.columns)})") from None

    def __iter__(self):
        return iter(self.columns)

    def __len__(self):
        return len(self.columns)

    def __repr__(self):
        cols = ", ".join(f"{c} [{self.units.get(c, '')}]" for c in self.columns)
        return f"<Probe {self.name}: {len(self.time)} samples; {cols}>"


class Frames(Sequence):
    """Depth-averaged void fraction frames of a probe/void_fraction_map: `values` is
    (frames, nz, nx), row 0 at the bottom (lowest z); `time` in s; cell centres `x`, `z` and
    cell edges `x_edges`, `z_edges` in m; `extent_mm` = (x_lo, x_hi, z_lo, z_hi) for imshow.
    frames[i] is one (nz, nx) frame."""

    def __init__(self, name, time, values, x0, z0, dx, dz):
        self.name, self.time, self.values = name, time, values
        nz, nx = values.shape[1:]
        self.nx, self.nz, self.x0, self.z0, self.dx, self.dz = nx, nz, x0, z0, dx, dz
        self.x_edges = x0 + dx * np.arange(nx + 1)
        self.z_edges = z0 + dz * np.arange(nz + 1)
        self.x = 0.5 * (self.x_edges[:-1] + self.x_edges[1:])
        self.z = 0.5 * (self.z_edges[:-1] + self.z_edges[1:])
        self.extent_mm = (1e3 * self.x_edges[0], 1e3 * self.x_edges[-1], 1e3 * self.z_edges[0], 1e3 * self.z_edges[-1])

    def __getitem__(self, index):
        return self.values[index]

    def __len__(self):
        return len(self.time)

    def nearest(self, t):
        """Index of the frame nearest time t."""
        if len(self.time) == 0:
            raise IndexError(f"frames {self.name!r} are empty")
        return int(np.argmin(np.abs(self.time - t)))

    def __repr__(self):
        return f"<Frames {self.name}: {len(self)} of {self.nz} x {self.nx} cells>"


def _read_probes(path):
    probes, frames = {}, {}
    with _open_h5(path) as f:
        root = _attrs(f)
        groups = []
        f.visititems(lambda name, obj: groups.append(name) if isinstance(obj, h5py.Group) and "time" in obj else None)
        for name in groups:
            g = f[name]
            time = np.asarray(g["time"][...], dtype=float)
            columns, units = {}, {}
            for col, ds in g.items():
                if col == "time" or not isinstance(ds, h5py.Dataset):
                    continue
                columns[col] = np.asarray(ds[...])
                units[col] = _text(ds.attrs["units"]) if "units" in ds.attrs else ""
            # A run that is writing may have extended some columns before the others: keep
            # the rows every column has.
            rows = min([len(time)] + [len(v) for v in columns.values()])
            time = time[:rows]
            columns = {k: v[:rows] for k, v in columns.items()}
            attrs = _attrs(g)
            probes[name] = Probe(name, time, columns, units, attrs)
            if "void_fraction" in columns and all(k in attrs for k in ("nx", "nz", "x0", "z0", "dx", "dz")):
                nx, nz = int(attrs["nx"]), int(attrs["nz"])
                values = columns["void_fraction"].reshape(rows, nz, nx)
                frames[name] = Frames(name, time, values, attrs["x0"], attrs["z0"], attrs["dx"], attrs["dz"])
    return root, probes, frames


# ---------------------------------------------------------------------------------------------
# Snapshot files: <name>.h5 with /snapshot_NNNNNN groups


def _snapshot_groups(f):
    found = [(int(m.group(1)), k) for k in f.keys() if (m := _SNAPSHOT.match(k)) and isinstance(f[k], h5py.Group)]
    return [k for _, k in sorted(found)]


def _group_time(g):
    if "time" in g.attrs:
        return float(np.asarray(g.attrs["time"]).reshape(-1)[0])
    if "time" in g and isinstance(g["time"], h5py.Dataset):
        return float(np.asarray(g["time"][...]).reshape(-1)[0])
    return float("nan")


class FieldSnapshot(Mapping):
    """One snapshot of a probe/field_snapshot file: field name -> array (nz, ny, nx) or
    (nz, ny, nx, components), with `time`, `origin`, `spacing` (m, x y z), `cells` (nx, ny, nz)
    and `units`."""

    def __init__(self, time, arrays, units, origin, spacing, cells):
        self.time, self.arrays, self.units, self.origin, self.spacing, self.cells = time, arrays, units, origin, spacing, cells

    def __getitem__(self, name):
        return self.arrays[name]

    def __iter__(self):
        return iter(self.arrays)

    def __len__(self):
        return len(self.arrays)


class _SnapshotSeries(Sequence):
    """Snapshots stored one group each in an HDF5 file: series[i] opens the file, reads group i
    (retrying a read that meets the writer mid-snapshot) and returns what `_make` builds."""

    def __init__(self, name, path, groups, times):
        self.name, self.path, self.groups, self.times = name, path, groups, times

    def __len__(self):
        return len(self.groups)

    def __getitem__(self, index):
        return _retry(lambda: self._read(self.groups[index]))

    def _read(self, group):
        with _open_h5(self.path) as f:
            g = f[group]
            datasets = {k: v for k, v in g.items() if isinstance(v, h5py.Dataset)}
            arrays = {k: np.asarray(v[...]) for k, v in datasets.items()}
            units = {k: _text(v.attrs["units"]) for k, v in datasets.items() if "units" in v.attrs}
            return self._make(g, arrays, units)


class FieldSeries(_SnapshotSeries):
    """The snapshots of one probe/field_snapshot output (<name>.h5 beside <name>.xmf): `times`,
    `fields` (the names in the first snapshot); series[i] reads snapshot i (a FieldSnapshot)."""

    def __init__(self, name, path, groups, times, fields):
        super().__init__(name, path, groups, times)
        self.fields = fields

    def _make(self, g, arrays, units):
        return FieldSnapshot(_group_time(g), arrays, units, np.asarray(g.attrs.get("origin")),
                             np.asarray(g.attrs.get("spacing")), np.asarray(g.attrs.get("cells")).astype(int))

    def __repr__(self):
        return f"<FieldSeries {self.name}: {len(self)} snapshots of {', '.join(self.fields)}>"


class ParticleSnapshot:
    """One particle snapshot: `position` and `velocity` (N, 3) in m and m/s, `diameter` (N,) in m,
    `kind` (N,), `time` in s; any further datasets of the group (angular velocity, fluid force,
    contact count, ...) in `extra` by name; `units` by dataset name where the file says."""

    def __init__(self, time, arrays, units):
        self.time, self.units = time, units
        self.position = arrays.pop("position")
        self.velocity = arrays.pop("velocity", None)
        self.diameter = arrays.pop("diameter", None)
        self.kind = arrays.pop("kind", None)
        arrays.pop("time", None)
        self.extra = arrays

    def __len__(self):
        return len(self.position)

    def __repr__(self):
        return f"<ParticleSnapshot t = {self.time:g} s: {len(self)} particles>"


class ParticleSeries(_SnapshotSeries):
    """The snapshots of one probe/particle_snapshot output (<name>.h5): `times`; series[i]
    reads snapshot i (a ParticleSnapshot)."""

    def _make(self, g, arrays, units):
        return ParticleSnapshot(_group_time(g), arrays, units)

    def __repr__(self):
        return f"<ParticleSeries {self.name}: {len(self)} snapshots>"


def _read_snapshot_file(path):
    """('fields' | 'particles' | None, groups, times, field names) of a snapshot file."""
    with _open_h5(path) as f:
        groups = _snapshot_groups(f)
        if not groups:
            return None, [], np.zeros(0), []
        first = f[groups[0]]
        if "position" in first and isinstance(first["position"], h5py.Dataset):
            kind = "particles"
        elif "cells" in first.attrs:
            kind = "fields"
        else:
            return None, [], np.zeros(0), []
        names = [k for k, v in first.items() if isinstance(v, h5py.Dataset)]
        needed = ["position"] if kind == "particles" else names
        # A run that is writing may have created the last group and not yet filled it: keep
        # the snapshots before the first one that cannot be read or lacks a dataset.
        complete = []
        for g in groups:
            try:
                group = f[g]
                t = _group_time(group)
                if not all(n in group for n in needed):
                    break
            except (KeyError, OSError):
                break
            complete.append((g, t))
        groups = [g for g, _ in complete]
        times = np.array([t for _, t in complete])
        return kind, groups, times, names


# ---------------------------------------------------------------------------------------------
# A run


class Run:
    """A results directory of `vibrobed run`.

    probes     name -> Probe (every group of probes.h5 with a `time` dataset)
    frames     name -> Frames (the probe/void_fraction_map probes among them)
    fields     name -> FieldSeries (probe/field_snapshot files, <name>.h5)
    particles  name -> ParticleSeries (probe/particle_snapshot files, <name>.h5)
    pipeline   the resolved pipeline as dicts (pipeline_text: the YAML as stored)
    attrs      probes.h5's root attributes (vibrobed_version, created, ...)
    analysis   analysis/analysis.h5's attributes after `vibrobed analyze` (None before)
    """

    def __init__(self, path):
        self.path = os.fspath(path)
        self.reload()

    def reload(self):
        """Reads the directory again (a run still writing has more rows now)."""
        probes_h5 = os.path.join(self.path, "probes.h5")
        if not os.path.isdir(self.path):
            raise FileNotFoundError(f"{self.path}: no such results directory")
        self.probes, self.frames, self.attrs = {}, {}, {}
        if os.path.exists(probes_h5):
            self.attrs, self.probes, self.frames = _retry(lambda: _read_probes(probes_h5))
        self.pipeline_text = self.attrs.get("pipeline")
        if self.pipeline_text is None and os.path.exists(os.path.join(self.path, "pipeline.yaml")):
            with open(os.path.join(self.path, "pipeline.yaml"), encoding="utf-8") as f:
                self.pipeline_text = f.read()
        self.fields, self.particles = {}, {}
        for entry in sorted(os.listdir(self.path)):
            full = os.path.join(self.path, entry)
            if not entry.endswith(".h5") or entry == "probes.h5" or not os.path.isfile(full):
                continue
            try:
                kind, groups, times, names = _retry(lambda: _read_snapshot_file(full), attempts=3)
            except _TRANSIENT as e:  # not HDF5, or still unreadable: not ours to read now
                warnings.warn(f"{full}: skipped ({e})")
                continue
            name = entry[:-3]
            if kind == "fields":
                self.fields[name] = FieldSeries(name, full, groups, times, names)
            elif kind == "particles":
                self.particles[name] = ParticleSeries(name, full, groups, times)
        # A run in its first moments has its pipeline.yaml and maybe no data yet: an empty run.
        if not self.probes and not self.fields and not self.particles and self.pipeline_text is None:
            raise FileNotFoundError(f"{self.path}: no probes.h5, pipeline.yaml or snapshot files "
                                    "(is it a results directory?)")
        self.analysis = None
        analysis_h5 = os.path.join(self.path, "analysis", "analysis.h5")
        if os.path.exists(analysis_h5):
            def read_analysis():
                with _open_h5(analysis_h5) as f:
                    return _attrs(f)

            self.analysis = _retry(read_analysis)

    @property
    def pipeline(self):
        return None if self.pipeline_text is None else parse_pipeline(self.pipeline_text)

    def __repr__(self):
        return (f"<Run {self.path}: probes {sorted(self.probes)}, frames {sorted(self.frames)}, "
                f"fields {sorted(self.fields)}, particles {sorted(self.particles)}>")


def open_run(path):
    """Opens a results directory of `vibrobed run` (see Run)."""
    return Run(path)


# ---------------------------------------------------------------------------------------------
# A sweep


class Sweep:
    """The table `vibrobed sweep` gathered (sweep.h5): one row per run, in `run`, `method`,
    `amplitude` (m), `status`, `results_dir` and a numpy array per measured column in `columns`
    (cc_mean, cc_std, cc_pairs, diameter_mean, diameter_std, bubbles, spacing_mean, spacing_std,
    spacings; lengths in m)."""

    _TEXT = ("run", "method", "status", "results_dir")

    def __init__(self, path):
        self.path = os.fspath(path)
        h5 = os.path.join(self.path, "sweep.h5") if os.path.isdir(self.path) else self.path
        if not os.path.exists(h5):
            raise FileNotFoundError(f"{h5}: not found (run `vibrobed sweep` or `vibrobed sweep --gather-only` first)")
        self.file = h5
        self.dir = os.path.dirname(h5)
        with _open_h5(h5) as f:
            self.attrs = _attrs(f)
            for key in self._TEXT:
                setattr(self, key, [_text(v) for v in f[key][...]] if key in f else [])
            self.amplitude = np.asarray(f["amplitude"][...], dtype=float)
            self.columns = {k: np.asarray(v[...], dtype=float) for k, v in f.items()
                            if isinstance(v, h5py.Dataset) and k not in self._TEXT and k != "amplitude"}

    def __len__(self):
        return len(self.run)

    def methods(self):
        """Methods in order of first appearance (the order of the figures' legends)."""
        return list(dict.fromkeys(self.method))

    def series(self, column, error=None, scale=1.0):
        """method -> (amplitude in mm, column * scale, error * scale), sorted by amplitude, rows
        without an amplitude left out (as the C++ figures)."""
        out = {}
        for m in self.methods():
            rows = [i for i, mm in enumerate(self.method) if mm == m and np.isfinite(self.amplitude[i])]
            rows.sort(key=lambda i: self.amplitude[i])
            x = 1e3 * self.amplitude[rows]
            y = scale * self.columns[column][rows]
            e = scale * self.columns[error][rows] if error else np.full(len(rows), np.nan)
            out[m] = (x, y, e)
        return out

    def open_run(self, name):
        """The results directory of run `name`."""
        return open_run(self.results_dir[self.run.index(name)])


def open_sweep(path):
    """Opens a sweep's output directory (or its sweep.h5) (see Sweep)."""
    return Sweep(path)
