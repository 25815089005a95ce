#!/usr/bin/env bash
# Particle reductions of probe/scalar_series through a real run (Method 4 on the mini scene, 4 ms,
# tests/cli/data/particles_mini.yaml): every reduction is recomputed with numpy from the particle
# snapshot of the same time (positions, velocities, diameters and kinds from particles.h5, masses
# from the glass density), the kinetic energy also against the DEM's own sum
# (particles.kinetic_energy, bitwise), and the snapshot's contact counts against the overlaps of its
# spheres with each other and with the walls (the plate and lid where the shaker has put them, from
# probe/law_series). The snapshot files themselves are read with h5py and xml (particle_files.py).
set -u
vb="$1"; src="$2"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
py=""
for c in python3 /usr/bin/python3; do "$c" -c "import h5py, numpy" 2>/dev/null && { py=$c; break; }; done
[ -n "$py" ] || { echo "SKIP: no Python with h5py and numpy"; exit 77; }

OMP_NUM_THREADS=1 "$vb" run "$src/tests/cli/data/particles_mini.yaml" -o "$work/run" >"$work/log.txt" 2>&1 ||
  { cat "$work/log.txt"; fail "the mini run with particle outputs failed"; }

PYTHONPATH="$src/tests/cli" "$py" - "$work/run" <<'PY' || fail "see above"
import sys
import h5py
import numpy as np
from particle_files import check_xdmf, check_dump_matches

run = sys.argv[1]
rho = 2500.0                                     # the mini scene's glass
upper_lo, upper_hi = np.array([0.0, 0.0, 0.012]), np.array([0.02, 0.004, 0.04])
problems = []

def close(name, t, got, want, scale):
    if not abs(got - want) <= 1e-12 * scale:
        problems.append(f"t = {t}: {name} = {got!r}, from the snapshot {want!r}")

for base in ("particles", "upper", "distributor_half"):
    check_xdmf(f"{run}/{base}.h5", f"{run}/{base}.xmf")
frames = check_dump_matches(f"{run}/particles.h5", f"{run}/particles.dump")

snap = h5py.File(f"{run}/particles.h5", "r")
probes = h5py.File(f"{run}/probes.h5", "r")
red, mon, laws = probes["reductions"], probes["monitors"], probes["laws"]
by_time = {snap[g].attrs["time"]: snap[g] for g in snap if g.startswith("snapshot_")}
times = red["time"][:]
assert len(times) == 5 and set(times) == set(by_time), (times, sorted(by_time))
assert red["com_z"].attrs["units"] == "m" and red["temperature"].attrs["units"] == "m^2/s^2", "units"

for i, t in enumerate(times):
    g = by_time[t]
    x, v, d, kind, ids = g["position"][:], g["velocity"][:], g["diameter"][:], g["kind"][:], g["id"][:]
    r = d / 2
    m = rho * 4.0 / 3.0 * np.pi * r**3
    free = kind == 0
    xf, vf, mf = x[free], v[free], m[free]
    M = mf.sum()
    u = (mf[:, None] * vf).sum(0) / M
    vscale = max(np.sqrt((vf**2).sum(1).max()), 1e-30)
    want = {
        "free_count": (free.sum(), 1), "all_count": (len(kind), 1),
        "kinetic_energy": ((0.5 * mf * (vf**2).sum(1)).sum(), 0.5 * M * vscale**2),
        "com_z": ((mf * xf[:, 2]).sum() / M, 0.04),
        "com_x_distributor": ((m[~free] * x[~free, 0]).sum() / m[~free].sum(), 0.02),
        "mean_vz": (u[2], vscale),
        "rms_v": (np.sqrt((mf * (vf**2).sum(1)).sum() / M), vscale),
        "rms_vx": (np.sqrt((mf * vf[:, 0] ** 2).sum() / M), vscale),
        "temperature": ((mf * ((vf - u) ** 2).sum(1)).sum() / M / 3, vscale**2),
        "temperature_z": ((mf * (vf[:, 2] - u[2]) ** 2).sum() / M, vscale**2),
        "height_p50": (np.percentile(xf[:, 2], 50), 0.04),
        "height_p95": (np.percentile(xf[:, 2], 95), 0.04),
    }
    inside = free & np.all((x >= upper_lo) & (x <= upper_hi), axis=1)
    every_kind_inside = np.all((x >= upper_lo) & (x <= upper_hi), axis=1)
    want["upper_count"] = (inside.sum(), 1)
    want["upper_ke"] = ((0.5 * m[inside] * (v[inside] ** 2).sum(1)).sum(), 0.5 * M * vscale**2)
    want["upper_com_z"] = ((m[every_kind_inside] * x[every_kind_inside, 2]).sum() / m[every_kind_inside].sum(), 0.04)
    for name, (value, scale) in want.items():
        close(name, t, red[name][i], value, scale)
    # The DEM sums the same kinetic energy in the same order: bitwise equal.
    if red["kinetic_energy"][i] != red["dem_kinetic_energy"][i]:
        problems.append(f"t = {t}: reduction {red['kinetic_energy'][i]!r} != DEM {red['dem_kinetic_energy'][i]!r}")
    if mon["bed_height"][i] != (xf[:, 2] + r[free]).max():
        problems.append(f"t = {t}: the DEM's bed height is not the top of the snapshot's highest free sphere")

    # Contacts: free pairs closer than their radii (the distributor is left out of the contact search
    # below the plate, so it counts none) and the walls: the sides at x = 0, 0.02 and y = 0, 0.004,
    # the floor at 0, the lid at 0.04 + delta and the plate at 0.0083 + delta.
    delta = laws["shaker.displacement"][i]
    assert laws["time"][i] == t
    want_contacts = np.zeros(len(kind), np.int64)
    fi = np.flatnonzero(free)
    X, R = x[fi], r[fi]
    for a in range(0, len(fi), 500):
        dx = X[a:a + 500, None, 0] - X[None, :, 0]
        dy = X[a:a + 500, None, 1] - X[None, :, 1]
        dz = X[a:a + 500, None, 2] - X[None, :, 2]
        rs = R[a:a + 500, None] + R[None, :]
        touching = dx * dx + dy * dy + dz * dz < rs * rs
        want_contacts[fi[a:a + 500]] += touching.sum(1) - 1          # less the particle itself
    for axis, at, sign in ((0, 0.0, 1), (0, 0.02, -1), (1, 0.0, 1), (1, 0.004, -1), (2, 0.0, 1),
                           (2, 0.04 + delta, -1), (2, 0.0083 + delta, 1)):
        dist = (X[:, axis] - at) if sign > 0 else (at - X[:, axis])
        want_contacts[fi] += (dist < R) & (dist > -R)
    got = g["contacts"][:]
    if not np.array_equal(got, want_contacts):
        bad = np.flatnonzero(got != want_contacts)
        problems.append(f"t = {t}: contact counts of {len(bad)} particles differ, e.g. id {ids[bad[0]]}: "
                        f"{got[bad[0]]} != {want_contacts[bad[0]]}")
    # The fluid force: zero before the coupling's first step, then finite on every particle and
    # lifting the bed (the gas flows up through it).
    ff = g["fluid_force"][:]
    if (t == 0 and np.any(ff != 0)) or (t > 0 and not (np.isfinite(ff).all() and ff[free, 2].sum() > 0)):
        problems.append(f"t = {t}: fluid force {'not zero' if t == 0 else 'not finite or not upwards'}")
    if i == len(times) - 1:
        mean_contacts = want_contacts[free].mean()

# The filtered snapshots hold exactly the particles their filters pick from the full one.
for base, pick in (("upper", lambda g: (g["kind"][:] == 0) & np.all((g["position"][:] >= upper_lo) &
                                        (g["position"][:] <= upper_hi), axis=1) & (g["id"][:] % 3 == 0)),
                   ("distributor_half", lambda g: (g["kind"][:] == 1) & (g["id"][:] % 2 == 0))):
    part = h5py.File(f"{run}/{base}.h5", "r")
    groups = sorted(k for k in part if k.startswith("snapshot_"))
    assert [part[k].attrs["time"] for k in groups] == [0.0, 0.002, 0.004], base
    for k in groups:
        full = by_time[part[k].attrs["time"]]
        sel = pick(full)
        for col in ("id", "position", "velocity", "diameter", "kind"):
            if not np.array_equal(part[k][col][:], full[col][:][sel]):
                problems.append(f"{base}/{k}: {col} is not the filter's pick of the full snapshot")
        if not sel.any():
            problems.append(f"{base}/{k}: the filter picks nobody, so this checks nothing")

for p in problems:
    print("FAIL:", p)
if not problems:
    print(f"particle_reductions: {len(times)} samples of 15 reductions match numpy on the snapshots; "
          f"{len(frames)} dump frames match the .h5; mean contacts per free particle at t = {times[-1]}: "
          f"{mean_contacts:.2f}")
sys.exit(1 if problems else 0)
PY
echo "cli particle_reductions: all checks passed"
