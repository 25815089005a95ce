#!/usr/bin/env bash
# probe/particle_snapshot's files read by other programs than vibrobed (h5py, Python's xml module,
# a plain parser of the LAMMPS dump text: particle_files.py), on a pour (tests/cli/data/
# particles_pour.yaml, DEM only, 40 ms):
#  1. every DataItem of the .xmf names a dataset of the .h5 with the shape and number type it
#     declares, the times are the snapshots', an empty selection is kept in the .h5 and left out of
#     the .xmf, the dump holds the .h5's values exactly, the filtered file holds exactly the
#     particles its region, kind and stride pick from the full one, the dump's box is the region or
#     the spheres' bounding box;
#  2. read while the run writes (a reader polling the .xmf, the .h5 and the dump every 20 ms sees
#     the snapshots arrive, each one complete, and the run is not disturbed);
#  3. resumed from a checkpoint older than the last snapshots (as after a crash), with a
#     half-written group and half a dump frame left behind: the later snapshots are dropped and
#     rewritten, and the files equal those of the uninterrupted run (HDF5 values bitwise, .xmf and
#     .dump byte for byte);
#  4. the README's examples (section "Particles: snapshots and bed measures") validate on the mini
#     scene, and its Python lines read a snapshot.
set -u
vb="$1"; src="$2"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
py=""
for c in python3 /usr/bin/python3; do "$c" -c "import h5py, numpy" 2>/dev/null && { py=$c; break; }; done
[ -n "$py" ] || { echo "SKIP: no Python with h5py and numpy"; exit 77; }
export OMP_NUM_THREADS=1 PYTHONPATH="$src/tests/cli"
pipe="$src/tests/cli/data/particles_pour.yaml"
run() { "$@" >"$work/out.txt" 2>&1; local rc=$?; [ $rc -eq 0 ] || { cat "$work/out.txt"; fail "'$*' exited $rc"; }; }

# 1. The files of a finished run.
run "$vb" run "$pipe" -o "$work/straight" --set run.checkpoint.every=-1
"$py" - "$work/straight" <<'PY' || fail "snapshot files (see above)"
import sys
import h5py
import numpy as np
from particle_files import check_xdmf, check_dump_matches

run = sys.argv[1]
grids = {b: check_xdmf(f"{run}/{b}.h5", f"{run}/{b}.xmf") for b in ("particles", "low", "high")}
full = h5py.File(f"{run}/particles.h5", "r")
names = sorted(k for k in full if k.startswith("snapshot_"))
times = [full[k].attrs["time"] for k in names]
assert np.allclose(times, np.arange(9) * 0.005, rtol=0, atol=1e-15), times
assert [t for t, _, _ in grids["particles"]] == times, "the .xmf does not list every snapshot"
assert "pipeline" in full.attrs, "no resolved pipeline in particles.h5"
units = {"position": "m", "velocity": "m/s", "diameter": "m", "kind": "1", "id": "1",
         "angular_velocity": "rad/s", "contacts": "1"}
for k in names:
    g = full[k]
    assert {c: g[c].attrs["units"] for c in g if c != "vertices"} == units, dict(g.attrs)
    assert list(g["vertices"][:]) == list(range(int(g.attrs["count"]))), k
    assert g["position"].shape == (1600, 3) and g["contacts"].dtype.kind == "i", k
assert full[names[-1]]["contacts"][:].sum() > 0, "no contacts counted in the settled bed"

lo, hi = np.array([0.0, 0.0, 0.0]), np.array([0.006, 0.005, 0.003])
low = h5py.File(f"{run}/low.h5", "r")
for (t, step, box, cols), k in zip(check_dump_matches(f"{run}/low.h5", f"{run}/low.dump"), names):
    g, part = full[k], low[k]
    pick = (g["kind"][:] == 0) & np.all((g["position"][:] >= lo) & (g["position"][:] <= hi), axis=1) & (g["id"][:] % 2 == 0)
    assert pick.any(), f"{k}: the region picks nobody"
    for col in units:
        if col in part:
            assert np.array_equal(part[col][:], g[col][:][pick]), f"low/{k}/{col} is not the filter's pick"
    assert np.array_equal(box, np.stack([lo, hi], 1)), f"low.dump box at t = {t}: {box}"
for t, step, box, cols in check_dump_matches(f"{run}/particles.h5", f"{run}/particles.dump"):
    g = full[names[times.index(t)]]
    r = g["diameter"][:] / 2
    want = np.stack([(g["position"][:] - r[:, None]).min(0), (g["position"][:] + r[:, None]).max(0)], 1)
    assert np.array_equal(box, want), f"particles.dump box at t = {t}: {box}, the spheres span {want}"
    assert step == round(t / 1e-5), (t, step)

high = h5py.File(f"{run}/high.h5", "r")
counts = [int(high[k].attrs["count"]) for k in sorted(high)]
assert counts[0] > 0 and counts[-1] == 0, f"high: counts {counts}; the region should empty as the beads fall"
assert len(grids["high"]) == sum(c > 0 for c in counts), "the .xmf of high should list only non-empty snapshots"
assert high[sorted(high)[-1]]["position"].shape == (0, 3)
print(f"snapshot files: {len(names)} snapshots of 1600 particles, low {[int(low[k].attrs['count']) for k in names]}, "
      f"high {counts}")
PY

# 2. Read while the run writes.
"$vb" run "$pipe" -o "$work/live" --set run.end_time=0.1 --set components.snap.every=0.001 >"$work/live.log" 2>&1 &
pid=$!
HDF5_USE_FILE_LOCKING=FALSE "$py" - "$work/live" "$pid" <<'PY' || { kill $pid 2>/dev/null; fail "live reading (see above)"; }
import os, sys, time
from particle_files import check_xdmf, read_dump, Problem

run, pid = sys.argv[1], int(sys.argv[2])
seen, dumps, retries = set(), set(), 0
def running():  # the run is bash's child, not ours: ask /proc (a zombie has finished too)
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False

while running():
    try:
        if os.path.exists(f"{run}/particles.xmf"):
            seen.add(len(check_xdmf(f"{run}/particles.h5", f"{run}/particles.xmf", live=True)))
        if os.path.exists(f"{run}/particles.dump"):
            dumps.add(len(read_dump(f"{run}/particles.dump", live=True)))
    # Caught in the middle of the writer's update of the .h5 (h5py: OSError, RuntimeError "addr
    # overflow", ...), which the writer holds open only while it writes a snapshot: try again.
    except (OSError, KeyError, RuntimeError, ValueError, Problem):
        retries += 1
    time.sleep(0.02)
print(f"live reading: saw {sorted(seen)} snapshots in the .xmf and {sorted(dumps)} frames in the dump "
      f"while the run wrote ({retries} reads retried)")
sys.exit(0 if len([n for n in seen if 0 < n < 101]) >= 2 and len([n for n in dumps if 0 < n < 101]) >= 2 else 1)
PY
wait $pid || { cat "$work/live.log"; fail "the run that was read while it wrote failed"; }
"$py" -c "
from particle_files import check_xdmf
assert len(check_xdmf('$work/live/particles.h5', '$work/live/particles.xmf')) == 101" || fail "the live run's final files"

# 3. Resume from a checkpoint before the last snapshots, with debris of a crash left behind.
run "$vb" run "$pipe" -o "$work/split" --set run.checkpoint.every=0.02 --set run.checkpoint.keep=10
rm "$work/split/checkpoints/checkpoint_000000000004000.h5" || fail "no checkpoint at t = 0.04"
"$py" - "$work/split" <<'PY' || fail "could not leave the crash debris"
import sys, h5py
run = sys.argv[1]
with h5py.File(f"{run}/particles.h5", "a") as f:
    assert len([k for k in f if f[k].attrs["time"] > 0.02]) == 4   # written after the checkpoint kept
    f.create_group("snapshot_000009").attrs["time"] = 0.045          # no `count`: cut short
for base in ("particles", "low"):
    with open(f"{run}/{base}.dump", "a") as d:
        d.write("ITEM: TIME\n0.045\nITEM: TIMESTEP\n4500\nITEM: NUMBER OF ATOMS\n1600\nITEM: BOX BOUNDS ff ff ff\n0 1\n")
PY
run "$vb" run --resume "$work/split"
grep -q "restarting from .*checkpoint_000000000002000.h5" "$work/out.txt" || fail "did not restart from t = 0.02: $(cat "$work/out.txt")"
for b in particles low high; do
  "$vb" diff "$work/straight/$b.h5" "$work/split/$b.h5" --rtol 0 --atol 0 >"$work/diff.txt" 2>&1 ||
    { cat "$work/diff.txt"; fail "$b.h5 of the resumed run differs from the uninterrupted run"; }
  cmp "$work/straight/$b.xmf" "$work/split/$b.xmf" || fail "$b.xmf differs after the resume"
done
for b in particles low; do cmp "$work/straight/$b.dump" "$work/split/$b.dump" || fail "$b.dump differs after the resume"; done
"$py" - "$work/straight" "$work/split" <<'PY' || fail "snapshot groups after the resume"
import sys, h5py
a, b = (h5py.File(f"{d}/particles.h5", "r") for d in sys.argv[1:])
assert sorted(a) == sorted(b), (sorted(a), sorted(b))
for k in a:
    assert all(a[k].attrs[n] == b[k].attrs[n] for n in ("time", "step", "count")), k
PY
# 4. The README's examples.
awk -v dir="$work" '/^## Particles: snapshots/{f=1; next} /^## /{f=0} f&&/^```yaml/{n++; g=1; next}
  f&&/^```python/{p=1; next} /^```/{g=0; p=0; next} g{print > (dir "/example" n ".txt")} p{print > (dir "/example.py")}' "$src/README.md"
for k in 1 2; do
  [ -s "$work/example$k.txt" ] || fail "README example $k not found"
  { echo "extend: $src/pipelines/mini/method4.yaml"; echo "components:"; cat "$work/example$k.txt"; } >"$work/example$k.yaml"
  run "$vb" check "$work/example$k.yaml"
done
sed -i "s#results/m4/particles.h5#$work/straight/particles.h5#" "$work/example.py"
echo 'assert x.shape == (len(d), 3) and last.attrs["time"] == 0.04' >>"$work/example.py"
"$py" "$work/example.py" || fail "the README's Python example"
echo "cli particle_snapshot: all checks passed"
