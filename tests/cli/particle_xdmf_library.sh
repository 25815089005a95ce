#!/usr/bin/env bash
# probe/particle_snapshot's .xmf read through the XDMF 3 library, which ParaView's Xdmf3 readers
# are built on (tests/tools/xdmf_read.cpp, built where libxdmf-dev is installed): on the pour of
# tests/cli/data/particles_pour.yaml, every non-empty snapshot is one grid at its time with one
# Polyvertex cell per particle (the library counts cells from the connectivity, so without it
# ParaView would see points and no cells), and every attribute holds the .h5's values, checked
# by their number, type and sum against h5py.
set -u
vb="$1"; src="$2"
reader="$(dirname "$vb")/tests/xdmf_read"
[ -x "$reader" ] || { echo "SKIP: $reader not built (install libxdmf-dev, see packages.txt)"; exit 77; }
py=""
for c in python3 /usr/bin/python3; do "$c" -c "import h5py, numpy" 2>/dev/null && { py=$c; break; }; done
[ -n "$py" ] || { echo "SKIP: no Python with h5py and numpy"; exit 77; }
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

OMP_NUM_THREADS=1 "$vb" run "$src/tests/cli/data/particles_pour.yaml" -o "$work/run" --set run.checkpoint.every=-1 \
  >"$work/log.txt" 2>&1 || { cat "$work/log.txt"; fail "the pour failed"; }
for b in particles low high; do
  "$reader" "$work/run/$b.xmf" >"$work/$b.txt" 2>&1 || { cat "$work/$b.txt"; fail "the XDMF library cannot read $b.xmf"; }
done
"$py" - "$work" <<'PY' || fail "see above"
import sys
import h5py
import numpy as np

work = sys.argv[1]
problems, grids = [], 0
for base in ("particles", "low", "high"):
    lines = [l.split() for l in open(f"{work}/{base}.txt")]
    head = lines.pop(0)
    h5 = h5py.File(f"{work}/run/{base}.h5", "r")
    names = [k for k in sorted(h5) if int(h5[k].attrs["count"]) > 0]
    if head[:3] != ["collection", base, "temporal"] or int(head[4]) != len(names):
        problems.append(f"{base}: the library sees {' '.join(head)}; the .h5 has {len(names)} non-empty snapshots")
        continue
    for line in lines:
        if line[0] == "grid":
            name = line[1]
            g = h5[names.pop(0)]
            n = int(g.attrs["count"])
            want = ["grid", g.name[1:], "time", float(g.attrs["time"]), "points", n, "cells", n, "topology", "Polyvertex"]
            got = [line[0], name, line[2], float(line[3]), line[4], int(line[5]), line[6], int(line[7]), line[8], line[9]]
            if got != want:
                problems.append(f"{base}: the library sees {got}, the .h5 holds {want}")
            if not np.isclose(float(line[11]), g["position"][:].sum(), rtol=1e-12, atol=0):
                problems.append(f"{base}/{name}: coordinates sum to {line[11]} in the library, {g['position'][:].sum()} in h5py")
            grids += 1
        else:
            _, attr, centre, size, kind, total = line
            ds = g[attr][:]
            want_kind = "Int" if ds.dtype.kind == "i" else "Float"
            if centre != "Node" or int(size) != ds.size or kind != want_kind or \
                    not np.isclose(float(total), ds.sum(), rtol=1e-12, atol=0):
                problems.append(f"{base}/{g.name}/{attr}: the library sees {line[2:]}, h5py {ds.size} {ds.dtype} sum {ds.sum()}")
    if names:
        problems.append(f"{base}: the library does not list {names}")
for p in problems:
    print("FAIL:", p)
if not problems:
    print(f"particle_xdmf_library: {grids} grids read through the XDMF 3 library match the .h5")
sys.exit(1 if problems else 0)
PY
echo "cli particle_xdmf_library: all checks passed"
