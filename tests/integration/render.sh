#!/usr/bin/env bash
# scripts/render on a short coupled run (the coarse E = 1 GPa shell to 8 ms, a snapshot every 4
# steps): the frames are the snapshots picked evenly, each frame's time and pressure range in
# frames.csv are the HDF5 snapshot's (exact), the structure drawn is the snapshot nearest in
# time, every PNG has the same size, and the MP4 and the GIF hold one frame per PNG (ffprobe).
# A folder without fluid results is refused naming the file.
. "$(dirname "$0")/script_test.sh" "$1"
sed -e 's/^end_time: .*/end_time: 0.008/' -e 's/snapshot_every: 50/snapshot_every: 4/' \
  "$root/cases/water_entry_elastic_e1_frame_coarse.case" >"$work/shell.case"
"$root/scripts/run" "$work/shell.case" --output "$work/run" --no-build >"$work/run.txt" 2>&1 ||
  { cat "$work/run.txt"; fail "the run failed"; }
"$root/scripts/render" "$work/run" --frames 4 --to "$work/frames" >"$work/render.txt" 2>&1 ||
  { cat "$work/render.txt"; fail "scripts/render failed"; }
/usr/bin/python3 - "$work/run" "$work/frames" <<'PY' || fail "the frames do not match the run"
import csv, glob, os, struct, subprocess, sys
import h5py
import numpy as np
run, frames = sys.argv[1:3]
with h5py.File(os.path.join(run, "fluid.h5")) as f:
    snaps = [(float(f["snapshots"][n].attrs["time"]), f["snapshots"][n]["p"][:],
              f["snapshots"][n]["kind"][:]) for n in sorted(f["snapshots"])]
with h5py.File(os.path.join(run, "structure.h5")) as f:
    structure = [float(f["snapshots"][n].attrs["time"]) for n in sorted(f["snapshots"])]
assert len(snaps) >= 6, len(snaps)
rows = list(csv.DictReader(open(os.path.join(frames, "frames.csv"))))
picked = [round(i * (len(snaps) - 1) / 3) for i in range(4)]
assert len(rows) == 4, rows
for row, i in zip(rows, picked):
    t, p, kind = snaps[i]
    assert abs(float(row["time"]) - t) <= 1e-9, (row, t)
    wet = p[kind == 0]
    assert abs(float(row["p_max"]) - wet.max()) <= 1e-5 * max(wet.max(), 1), (row, wet.max())
    nearest = min(structure, key=lambda s: abs(s - t))
    assert abs(float(row["structure_time"]) - nearest) <= 1e-9, (row, nearest)
pngs = sorted(glob.glob(os.path.join(frames, "frame_*.png")))
assert len(pngs) == 4, pngs
sizes = {struct.unpack(">II", open(p, "rb").read()[16:24]) for p in pngs}  # IHDR width, height
assert len(sizes) == 1, sizes
for movie in ("animation.mp4", "animation.gif"):
    out = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
                          "-show_entries", "stream=nb_read_frames", "-of", "csv=p=0",
                          os.path.join(frames, movie)], capture_output=True, text=True, check=True)
    assert int(out.stdout.strip()) == 4, (movie, out.stdout)
print("frames", [r["time"] for r in rows], "size", sizes)
PY
mkdir -p "$work/empty"
"$root/scripts/render" "$work/empty" >"$work/empty.txt" 2>&1 && fail "a folder without results rendered"
grep -q "$work/empty/fluid.h5: no such file" "$work/empty.txt" || { cat "$work/empty.txt"; fail "the missing file is not named"; }
echo "PASS: scripts/render's frames, times, pressure ranges, structure and animations"
rm -rf "$work"
