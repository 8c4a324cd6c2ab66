#!/usr/bin/env bash
# The results in ParaView 5.11 (Debian's python3-paraview), as a user opens them: the fluid's and
# the structure's XDMF files of the coarse E = 1 GPa shell, of frames (line cells) and of plane
# elements (quads), read by each of ParaView's XDMF readers and checked against the HDF5 data,
# and one frame rendered (under Xvfb: Debian's ParaView renders through X). See paraview_check.py.
# Then the interface arrays against the physics: unit outward normals on the fluid's interface
# particles, and the structure's nodal fluid load summing to its series' fluid force, with the
# received nodal pressures non-negative and (on the ring) lumping to the same resultant.
set -u
build=$1
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
export OMP_NUM_THREADS=2 MPSFEM_BUILD_DIR=$build
for name in water_entry_elastic_e1_frame_coarse water_entry_elastic_e1_plane_coarse; do
  "$root/scripts/run" "$name" --output "$work/$name" --no-build >"$work/$name.txt" 2>&1 ||
    { cat "$work/$name.txt"; echo "FAIL: $name did not run"; exit 1; }
  xvfb-run -a pvbatch "$root/tests/integration/paraview_check.py" "$work/$name" "$work/$name.png" >"$work/check.txt" 2>&1
  code=$?
  grep -E "^(paraview_check|FAIL)" "$work/check.txt"
  [ "$code" -eq 0 ] || { tail -n 20 "$work/check.txt"; echo "FAIL: $name in ParaView"; exit 1; }
  # The interface arrays: the fluid's interface particles carry unit normals pointing out of
  # the cylinder (every other particle 0); the structure's nodal fluid load sums to the fluid
  # force in its series at each snapshot (to the series' 12 digits).
  /usr/bin/python3 - "$work/$name" <<'PY' || { echo "FAIL: $name: interface arrays"; exit 1; }
import csv, sys
import h5py
import numpy as np
out = sys.argv[1]
with h5py.File(out + "/fluid.h5") as f:
    g = f["snapshots"][sorted(f["snapshots"])[-1]]
    n, kind, pts = g["normal"][:], g["kind"][:], g["points"][:]
    length = np.linalg.norm(n, axis=1)
    on = length > 0
    assert on.sum() > 20 and np.all(kind[on] == 1), (on.sum(), set(kind[on]))
    assert np.allclose(length[on], 1.0, atol=1e-12) and np.all(n[:, 2] == 0)
    centre = pts[on].mean(axis=0)
    assert np.all(((pts[on] - centre) * n[on]).sum(axis=1) > 0), "a normal points into the body"
rows = {round(float(r["t"]), 9): r for r in csv.DictReader(open(out + "/structure_series.csv"))}
with h5py.File(out + "/structure.h5") as f:
    checked = 0
    for name in sorted(f["snapshots"]):
        g = f["snapshots"][name]
        t = round(float(g.attrs["time"]), 9)
        if t == 0 or t not in rows:
            continue
        total = g["fluid_force"][:].sum(axis=0)
        fx, fy = float(rows[t]["fx"]), float(rows[t]["fy"])
        scale = max(abs(fx), abs(fy))
        assert abs(total[0] - fx) <= 1e-9 * scale and abs(total[1] - fy) <= 1e-9 * scale, (t, total, fx, fy)
        p = g["pressure"][:]
        assert p.min() >= 0, (t, p.min())  # MPS pressures are clipped at 0; KFBI weights are positive
        if "frame" in out and scale > 100:
            # The ring's received pressures, lumped at its nodes (-sum p n A, n radial from the
            # centroid, A = 2 pi R / nodes), against the consistent load's resultant: 1.9-3.3%
            # apart where the load exceeds 100 N/m (the face lies t/2 outside the nodes, and
            # the consistent load integrates along the segments); asserted within 5%.
            x, y = g["x"][:], g["y"][:]
            r = np.hypot(x - x.mean(), y - y.mean())
            area = 2 * np.pi * r.mean() / len(x)
            lumped = -np.array([(p * (x - x.mean()) / r).sum(), (p * (y - y.mean()) / r).sum()]) * area
            assert np.hypot(*(lumped - total[:2])) <= 0.05 * np.hypot(*total[:2]), (t, lumped, total)
        checked += 1
    assert checked >= 2, checked
print(f"interface: {on.sum()} fluid interface normals, nodal fluid load = series force at {checked} snapshots")
PY
done
echo "PASS: every XDMF file opens in Xdmf3ReaderS, Xdmf3ReaderT and XDMFReader, matching the HDF5 data"
rm -rf "$work"
