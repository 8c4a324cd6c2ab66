#!/usr/bin/env bash
# A full output disk (a 3 MiB tmpfs, MPSFEM_DISK_SIZE for a sweep; root mounts it, as on this
# project's machines and CI): the coarse half-buoyant entry fills it within its first steps. The
# first write that fails, or finds no room kept for the next one, stops the run with one line
# naming the file ("<file>: no space left on device at t = ..."), the other processes stop
# cleanly (exit 1, no crash), none is left, and every result written before the fault reads
# back: each HDF5 file with every dataset in full, each HDF5 series with every row of its CSV,
# each XDMF listing every snapshot of its HDF5 file, each CSV ending on a whole row. A 200 KiB
# disk stops at start-up, naming the file. Exit 77 (skipped) where no tmpfs can be mounted.
set -u
build=$1
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
export OMP_NUM_THREADS=2 MPSFEM_BUILD_DIR=$build
fail() { echo "FAIL: $*"; umount "$work/disk" 2>/dev/null; exit 1; }
mkdir -p "$work/disk"
mount -t tmpfs -o size=${MPSFEM_DISK_SIZE:-3m} tmpfs "$work/disk" 2>/dev/null || { echo "SKIPPED: cannot mount a tmpfs here"; exit 77; }

"$root/scripts/run" water_entry_rigid_half_buoyant_coarse --output "$work/disk/run" --no-build >"$work/run.txt" 2>&1 &&
  fail "the run on a full disk exited 0"
cat "$work/run.txt"
grep -qE "^scripts/run: [a-z_]+ exited with 1: [a-z_]+: error: (.*: )?$work/disk/run/[a-z_]+\.(h5|csv|xdmf): no space left on device at t = [0-9.e-]+ s$" "$work/run.txt" ||
  fail "no one-line 'no space left on device at t = ...' naming the file"
# The process named is the one whose write failed first.
first=$(sed -n 's/.*FAILED: \([a-z_]*\) failed first.*/\1/p' "$work/run.txt")
grep -q "no space left on device at t = " "$work/disk/run/$first.log" 2>/dev/null ||
  fail "'$first' is named, but its log has no failed write"
grep -qE "exit (132|134|135|136|139)|Segmentation|core dumped" "$work/run.txt" && fail "a process crashed"
if pgrep -f "$work/disk" >/dev/null; then pgrep -af "$work/disk"; fail "processes left running"; fi
/usr/bin/python3 - "$work/disk/run" <<'PY' || fail "a result written before the fault does not read back"
import csv, os, sys, h5py
d = sys.argv[1]
checked = []
for f in sorted(os.listdir(d)):
    p = os.path.join(d, f)
    if f.endswith(".h5"):
        print("reading", f, flush=True)
        with h5py.File(p, "r") as h:
            sets = []
            h.visititems(lambda n, o: sets.append(o[()]) if isinstance(o, h5py.Dataset) else None)
        assert sets, f"{f}: no dataset"
        checked.append(f"{f} ({len(sets)} datasets)")
        if "snapshots" in h5py.File(p, "r"):  # the XDMF lists every snapshot the file holds
            listed = open(p[:-3] + ".xdmf").read().count("<Time Value=")
            held = len(h5py.File(p, "r")["snapshots"])
            assert listed == held, f"{f}: {held} snapshots, its XDMF lists {listed}"
        if "series" in h5py.File(p, "r"):  # every row its CSV has: the closing block fit too
            csv_rows = len(open(os.path.join(d, f[:-3].removesuffix("_series") + "_series.csv")).readlines()) - 1
            lengths = {len(c) for c in h5py.File(p, "r")["series"].values()}
            assert lengths == {csv_rows}, f"{f}: {lengths} rows, its CSV {csv_rows}"
    elif f.endswith(".csv"):
        text = open(p).read()
        rows = list(csv.reader(text.splitlines()))
        assert rows and text.endswith("\n"), f"{f}: no header or a partial row"
        assert all(len(r) == len(rows[0]) for r in rows), f"{f}: a partial row"
        checked.append(f"{f} ({len(rows) - 1} rows)")
assert len(checked) == 9, checked
print("read back:", ", ".join(checked))
PY
umount "$work/disk"

mount -t tmpfs -o size=200k tmpfs "$work/disk"
"$root/scripts/run" water_entry_rigid_half_buoyant_coarse --output "$work/disk/small" --no-build >"$work/small.txt" 2>&1 &&
  fail "the run on a 200 KiB disk exited 0"
# The first process to fail says so, or (when the disk had no room even for that line in its
# log) scripts/run says how little room there is.
grep -qE "^scripts/run: [a-z_]+ exited with 1( before joining the coupler)?: ([a-z_]+: error: (.*: )?$work/disk/small/[a-z0-9_.]+: (No space left on device \(at start-up\)|no space left on device at t = 0 s)|\(its log is empty; $work/disk/small has [0-9]+ KiB free\))$" "$work/small.txt" ||
  { cat "$work/small.txt"; fail "no start-up error naming the folder"; }
grep -qE "exit (132|134|135|136|139)|Segmentation" "$work/small.txt" && fail "a process crashed"
if pgrep -f "$work/disk" >/dev/null; then fail "processes left running"; fi
umount "$work/disk"
echo "PASS: a full disk stops the run naming the file, every result reads back; a 200 KiB disk is refused at start-up"
rm -rf "$work"
