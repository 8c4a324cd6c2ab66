#!/usr/bin/env bash
# The results in ParaView 5.11 (Debian's python3-paraview), as a user opens them: the fluid's and
# the structure's XDMF files of the coarse E = 1 GPa shell, of frames (line cells) and of plane
# elements (quads), read by each of ParaView's XDMF readers and checked against the HDF5 data,
# and one frame rendered (under Xvfb: Debian's ParaView renders through X). See paraview_check.py.
# Then the interface arrays against the physics: unit outward normals on the fluid's interface
# particles, and the structure's nodal fluid load summing to its series' fluid force, with the
# received pressures non-negative and, on the frames' wetted face (t/2 outside the mid-line),
# lumping to the same resultant.
set -u
build=$1
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
export OMP_NUM_THREADS=2 MPSFEM_BUILD_DIR=$build
for name in water_entry_elastic_e1_frame_coarse water_entry_elastic_e1_plane_coarse; do
  "$root/scripts/run" "$name" --output "$work/$name" --no-build >"$work/$name.txt" 2>&1 ||
    { cat "$work/$name.txt"; echo "FAIL: $name did not run"; exit 1; }
  # -noreset: by default Xvfb resets when its last client disconnects, and pvbatch opens and
  # closes the display several times; its next XOpenDisplay, landing in that reset, fails and VTK
  # aborts ("bad X server connection"). 7 of 20 runs of a one-sphere render failed so, 0 of 30
  # with -noreset (2026-12-20): the reason this test once failed, not the machine's load.
  xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" \
    pvbatch "$root/tests/integration/paraview_check.py" "$work/$name" "$work/$name.png" >"$work/check.txt" 2>&1
  code=$?
  grep -E "^(paraview_check|FAIL)" "$work/check.txt"
  # On a failure, the messages without the stack trace's frames.
  [ "$code" -eq 0 ] || { grep -v "^ *[0-9]* *0x" "$work/check.txt" | tail -n 20; echo "FAIL: $name in ParaView"; exit 1; }
  # The interface arrays: the fluid's interface particles carry unit normals pointing out of
  # the cylinder (every other particle 0); the structure's nodal fluid load sums to the fluid
  # force in its series at each snapshot (to the series' 12 digits).
  /usr/bin/python3 - "$work/$name" <<'PY' || { echo "FAIL: $name: interface arrays"; exit 1; }
import csv, re, sys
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
thickness = float(re.search(r"thickness: *([0-9.e+-]+)", open(out + "/input.case").read()).group(1))
with h5py.File(out + "/structure.h5") as f:
    checked, worst = 0, 0.0
    for name in sorted(f["snapshots"]):
        g = f["snapshots"][name]
        t = round(float(g.attrs["time"]), 9)
        if t == 0 or t not in rows:
            continue
        total = g["fluid_force"][:].sum(axis=0)
        fx, fy = float(rows[t]["fx"]), float(rows[t]["fy"])
        scale = max(abs(fx), abs(fy))
        assert abs(total[0] - fx) <= 1e-9 * scale and abs(total[1] - fy) <= 1e-9 * scale, (t, total, fx, fy)
        p, wetted = g["pressure"][:], g["wetted"][:] == 1
        assert p.min() >= 0, (t, p.min())  # MPS pressures are clipped at 0; KFBI weights are positive
        assert "plane" in out or np.all(g["fluid_force"][:][wetted] == 0)  # frames: load on the nodes
        if "frame" in out and scale > 100:
            # The ring's wetted face: its points lie t/2 outside the mid-line's nodes (2.5% of t,
            # the shell's ovalization), and the received pressures on it, lumped (-sum p n A, n
            # radial from the centroid, A = 2 pi R / points), give the consistent nodal load's
            # resultant: at most 0.07% apart where the load exceeds 100 N/m (linear along the
            # segments against lumped; 2 threads, 2026-12-17); asserted within 1%.
            x, y = g["x"][:], g["y"][:]
            cx, cy = x[~wetted].mean(), y[~wetted].mean()
            r = np.hypot(x - cx, y - cy)
            assert abs(r[wetted].mean() - r[~wetted].mean() - thickness / 2) <= 0.025 * thickness, \
                (t, r[wetted].mean() - r[~wetted].mean(), thickness)
            xf, yf, rf, pf = x[wetted] - cx, y[wetted] - cy, r[wetted], p[wetted]
            area = 2 * np.pi * rf.mean() / len(rf)
            lumped = -np.array([(pf * xf / rf).sum(), (pf * yf / rf).sum()]) * area
            error = np.hypot(*(lumped - total[:2])) / np.hypot(*total[:2])
            worst = max(worst, error)
            assert error <= 0.01, (t, lumped, total)
        checked += 1
    assert checked >= 2, checked
lumped = f", the wetted face's pressure lumped within {100 * worst:.2f}% of it" if "frame" in out else ""
print(f"interface: {on.sum()} fluid interface normals, nodal fluid load = series force at {checked} snapshots{lumped}")
PY
done
echo "PASS: every XDMF file opens in Xdmf3ReaderS, Xdmf3ReaderT and XDMFReader, matching the HDF5 data"
rm -rf "$work"
