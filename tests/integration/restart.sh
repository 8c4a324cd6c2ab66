#!/usr/bin/env bash
# Checkpoint and restart: coupled runs (fluid_mps with structure_rigid, and with structure_fem)
# stopped after their step-20 checkpoint and resumed give the same final state as the
# uninterrupted runs, bit for bit (same thread count).
set -u
build=$1
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
export OMP_NUM_THREADS=1 MPSFEM_BUILD_DIR=$build
for name in water_entry_rigid_half_buoyant_coarse water_entry_elastic_e1_frame_coarse; do
  dir="$work/$name"
  mkdir -p "$dir"
  sed -e 's/end_time: 0.1/end_time: 0.012/' -e 's/coupling { max_dt: 0.0004 }/coupling { max_dt: 0.0004 checkpoint_every: 20 }/' \
    "$root/cases/$name.case" >"$dir/run.case"
  "$root/scripts/run" "$dir/run.case" --output "$dir/full" --no-build >"$dir/full.txt" 2>&1 ||
    { cat "$dir/full.txt"; echo "FAIL: $name: the uninterrupted run failed"; exit 1; }
  "$root/scripts/run" "$dir/run.case" --output "$dir/resumed" --restart "$dir/full" --no-build >"$dir/resumed.txt" 2>&1 ||
    { cat "$dir/resumed.txt"; echo "FAIL: $name: the resumed run failed"; exit 1; }
  grep -q "resuming from step 20" "$dir/resumed.txt" || { cat "$dir/resumed.txt"; echo "FAIL: $name: not resumed from step 20"; exit 1; }
  a=$(tail -n 1 "$dir/full/structure_series.csv")
  b=$(tail -n 1 "$dir/resumed/structure_series.csv")
  [ "$a" = "$b" ] || { echo "FAIL: $name: final states differ"; echo "$a"; echo "$b"; exit 1; }
  echo "PASS: $name: identical final state after restart from step 20"
done
rm -rf "$work"
