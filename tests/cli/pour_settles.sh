#!/usr/bin/env bash
# Pouring (issue 3, verification 6): a poured monodisperse bed settles - its kinetic energy decays
# by orders of magnitude - and its bulk packing fraction lies between 0.58 and 0.64, the range of
# poured random packings of equal spheres: random close packing 0.64 (Scott & Kilgour 1969,
# J. Phys. D 2:863), poured/loose packings of frictional spheres 0.58-0.62 (Onoda & Liniger 1990,
# Phys. Rev. Lett. 64:2727; Scott 1960, Nature 188:908).
set -u
vb="$1"; src="$2"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
OMP_NUM_THREADS=2 "$vb" run "$src/tests/cli/data/pour.yaml" -o "$work/pour" >"$work/log.txt" 2>&1 || { cat "$work/log.txt"; echo "FAIL: pour did not run"; exit 1; }
/usr/bin/python3 - "$work/pour" <<'PY'
import sys, numpy as np, h5py
run = sys.argv[1]
ke = h5py.File(run + "/probes.h5", "r")["state/kinetic_energy"][:]
d = np.loadtxt(run + "/bed.csv", delimiter=",", skiprows=1)
centres, radii = d[:, :3], d[:, 3] / 2
top = np.sort(centres[:, 2])[-50]          # below the loose top layer
# Bulk: one diameter from the side walls and the floor, three radii below the top layer.
rng = np.random.default_rng(1)
pts = rng.uniform([5e-4, 5e-4, 1e-3], [7.5e-3, 4.5e-3, top - 1.5e-3], (20000, 3))
inside = np.zeros(len(pts), bool)
for c, r in zip(centres, radii):
    inside |= ((pts - c) ** 2).sum(1) < r * r
phi = inside.mean()
decay = ke[-1] / ke.max()
print(f"pour: {len(radii)} particles, KE max {ke.max():.3e} J -> final {ke[-1]:.3e} J (ratio {decay:.1e}), bulk packing fraction {phi:.3f}")
ok = decay < 1e-3 and 0.58 <= phi <= 0.64
sys.exit(0 if ok else 1)
PY
status=$?
[ $status = 0 ] && echo "cli pour_settles: passed" || echo "FAIL: pour did not settle into a packing fraction in [0.58, 0.64]"
exit $status
