"""Readers for probe/particle_snapshot's files that share no code with vibrobed: h5py for the
.h5, Python's xml module for the .xmf, a plain parser for the LAMMPS dump text. Used by
tests/cli/particle_snapshot.sh and particle_reductions.sh."""
import xml.etree.ElementTree as ET

import h5py
import numpy as np


class Problem(Exception):
    pass


def check_xdmf(h5_path, xmf_path, live=False):
    """Checks that the .xmf is an XDMF temporal collection of Polyvertex grids whose every HDF
    DataItem names a dataset of the .h5 (relative to the .xmf) with the shape and number type it
    declares, whose times are the groups' `time` attributes, and that it lists every non-empty
    complete snapshot of the .h5 in order (`live`: while a run writes, the .h5 may be a snapshot
    ahead, and only the newest grid's datasets are checked, to keep up). Returns
    [(time, group name, count)] of the grids."""
    root = ET.parse(xmf_path).getroot()
    if root.tag != "Xdmf":
        raise Problem(f"{xmf_path}: root element is {root.tag}, not Xdmf")
    collections = root.findall("./Domain/Grid")
    if len(collections) != 1 or collections[0].get("GridType") != "Collection" or \
            collections[0].get("CollectionType") != "Temporal":
        raise Problem(f"{xmf_path}: no single temporal collection under Domain")
    grids = []
    with h5py.File(h5_path, "r") as h5:
        all_grids = collections[0].findall("Grid")
        for number, grid in enumerate(all_grids):
            name = grid.get("Name")
            if live and number + 1 < len(all_grids):
                grids.append((float(grid.find("Time").get("Value")), name, int(grid.find("Topology").get("NumberOfElements"))))
                continue
            time = float(grid.find("Time").get("Value"))
            topo = grid.find("Topology")
            if topo.get("TopologyType") != "Polyvertex" or topo.get("NodesPerElement") != "1":
                raise Problem(f"{name}: topology is not Polyvertex with one node per element")
            n = int(topo.get("NumberOfElements"))
            # XDMF 3 counts the elements from the connectivity, so it must be there: 0 .. n-1.
            if topo.find("DataItem") is None:
                raise Problem(f"{name}: the Polyvertex topology has no connectivity")
            geometry = grid.find("Geometry")
            if geometry is None or geometry.get("GeometryType") != "XYZ":
                raise Problem(f"{name}: no XYZ geometry")
            items = [("topology", topo.find("DataItem")), ("geometry", geometry.find("DataItem"))]
            for a in grid.findall("Attribute"):
                if a.get("Center") != "Node":
                    raise Problem(f"{name}: attribute {a.get('Name')} is not node-centred")
                items.append((a.get("Name"), a.find("DataItem")))
                kind = a.get("AttributeType")
                width = 3 if kind == "Vector" else 1 if kind == "Scalar" else None
                dims = [int(d) for d in a.find("DataItem").get("Dimensions").split()]
                if width is None or (dims[1:] or [1])[0] != width:
                    raise Problem(f"{name}: attribute {a.get('Name')} is {kind} with dimensions {dims}")
            for label, item in items:
                if item.get("Format") != "HDF":
                    raise Problem(f"{name}/{label}: format {item.get('Format')}")
                file_part, path = item.text.strip().split(":", 1)
                if file_part != h5_path.rsplit("/", 1)[-1]:
                    raise Problem(f"{name}/{label}: refers to file {file_part}")
                if path not in h5:
                    raise Problem(f"{name}/{label}: {path} is not in {h5_path}")
                ds = h5[path]
                dims = tuple(int(d) for d in item.get("Dimensions").split())
                if ds.shape != dims or dims[0] != n:
                    raise Problem(f"{name}/{label}: {path} has shape {ds.shape}, the .xmf says {dims} of {n} points")
                if label == "topology" and not np.array_equal(ds[:], np.arange(n)):
                    raise Problem(f"{name}: the connectivity {path} is not 0 .. {n - 1}")
                want = {"Int": "i", "Float": "f"}[item.get("NumberType")]
                if ds.dtype.kind != want or ds.dtype.itemsize != int(item.get("Precision")):
                    raise Problem(f"{name}/{label}: {path} is {ds.dtype}, the .xmf says {item.get('NumberType')}"
                                  f"{item.get('Precision')}")
            g = h5[name]
            if g.attrs["time"] != time or int(g.attrs["count"]) != n:
                raise Problem(f"{name}: time/count {g.attrs['time']}/{g.attrs['count']} in the .h5, {time}/{n} in the .xmf")
            grids.append((time, name, n))
        listed = [name for _, name, _ in grids]
        expected = sorted(k for k in h5 if k.startswith("snapshot_") and "count" in h5[k].attrs
                          and int(h5[k].attrs["count"]) > 0)
        if listed != expected[:len(listed)] or (not live and len(listed) != len(expected)):
            raise Problem(f"{xmf_path} lists {listed}, the .h5 has the non-empty snapshots {expected}")
    times = [t for t, _, _ in grids]
    if times != sorted(times):
        raise Problem(f"{xmf_path}: times out of order {times}")
    return grids


def read_dump(path, live=False):
    """The complete frames of LAMMPS dump text: [(time, step, box (3x2), {column: array})].
    `live`: the file may be being written: its last frame, if incomplete, is left out, and only
    the newest complete frame's values are read (the others' columns are None), to keep up."""
    with open(path) as f:
        text = f.read()
    if live:
        # Only whole lines; and only the last frame or two are parsed (the writer appends whole
        # frames in order, so the ones before them are complete), to keep up with the writer.
        text = text[:text.rfind("\n") + 1]
        frames = text.count("ITEM: TIME\n")
        if frames > 2:
            second_last = text.rfind("ITEM: TIME\n", 0, text.rfind("ITEM: TIME\n"))
            return [None] * (frames - 2) + read_dump_text(path, text[second_last:], live=True)
    return read_dump_text(path, text, live)


def read_dump_text(path, text, live):
    lines = text.split("\n")

    def expect(cond, i, what):
        if not cond:
            raise Problem(f"{path}:{i + 1}: expected {what}, found {lines[i][:60]!r}")

    heads, i = [], 0  # (first line, atoms)
    while i + 1 < len(lines) and lines[i] == "ITEM: TIME":
        if live and (i + 6 >= len(lines) or i + 11 + int(lines[i + 5]) >= len(lines)):
            break
        expect(lines[i + 2] == "ITEM: TIMESTEP", i + 2, "ITEM: TIMESTEP")
        expect(lines[i + 4] == "ITEM: NUMBER OF ATOMS", i + 4, "ITEM: NUMBER OF ATOMS")
        expect(lines[i + 6] == "ITEM: BOX BOUNDS ff ff ff", i + 6, "ITEM: BOX BOUNDS ff ff ff")
        expect(lines[i + 10].startswith("ITEM: ATOMS "), i + 10, "ITEM: ATOMS")
        n = int(lines[i + 5])
        heads.append((i, n))
        i += 11 + n
    if not live:
        expect(i == len(lines) - 1 and lines[i] == "", min(i, len(lines) - 1), "the end of the file")

    frames = []
    for number, (i, n) in enumerate(heads):
        box = np.array([[float(v) for v in lines[i + 7 + k].split()] for k in range(3)])
        cols = None
        if not live or number + 1 == len(heads):
            names = lines[i + 10].split()[2:]
            rows = [lines[i + 11 + k].split() for k in range(n)]
            if any(len(r) != len(names) for r in rows):
                raise Problem(f"{path}: frame at line {i + 1} has rows of the wrong width")
            cols = {}
            for c, name in enumerate(names):
                values = [r[c] for r in rows]
                is_int = name in ("id", "type", "contacts")
                cols[name] = np.array([int(v) for v in values] if is_int else [float(v) for v in values],
                                      dtype=np.int64 if is_int else np.float64)
        frames.append((float(lines[i + 1]), int(lines[i + 3]), box, cols))
    return frames


def check_dump_matches(h5_path, dump_path):
    """Every dump frame holds exactly the .h5 snapshot of its time: the same particles in the same
    order, values that read back to the same doubles, type = kind + 1, radius = diameter / 2."""
    frames = read_dump(dump_path)
    with h5py.File(h5_path, "r") as h5:
        groups = sorted(k for k in h5 if k.startswith("snapshot_"))
        if len(frames) != len(groups):
            raise Problem(f"{dump_path} has {len(frames)} frames, {h5_path} {len(groups)} snapshots")
        for (time, step, box, cols), name in zip(frames, groups):
            g = h5[name]
            if g.attrs["time"] != time or g.attrs["step"] != step:
                raise Problem(f"{name}: time/step {g.attrs['time']}/{g.attrs['step']}, dump {time}/{step}")
            pairs = [("id", g["id"][:]), ("type", g["kind"][:] + 1), ("radius", g["diameter"][:] / 2)]
            for k, axis in enumerate("xyz"):
                pairs.append((axis, g["position"][:, k]))
                pairs.append(("v" + axis, g["velocity"][:, k]))
                if "angular_velocity" in g:
                    pairs.append(("omega" + axis, g["angular_velocity"][:, k]))
                if "fluid_force" in g:
                    pairs.append(("fluid_f" + axis, g["fluid_force"][:, k]))
            if "contacts" in g:
                pairs.append(("contacts", g["contacts"][:]))
            if set(cols) != {n for n, _ in pairs}:
                raise Problem(f"{name}: dump columns {sorted(cols)}, expected {sorted(n for n, _ in pairs)}")
            for col, want in pairs:
                if not np.array_equal(cols[col], want, equal_nan=want.dtype.kind == "f"):
                    raise Problem(f"{name}: dump column {col} differs from the .h5")
    return frames
