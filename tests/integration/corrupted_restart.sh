#!/usr/bin/env bash
# Damaged restart files: 4 KiB of random bytes written inside the step-20 fluid file (its HDF5
# structure left as it was) and the step-30 coupler file cut to half. Loaded directly, the fluid
# refuses the damaged file with one line naming it; resumed with --restart, the run passes over
# steps 30 and 20, saying why, and resumes from step 10 to the uninterrupted run's end, bit for bit.
# Another case resumed from these files is refused, naming the case that wrote them.
set -u
build=$1
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
export OMP_NUM_THREADS=2 MPSFEM_BUILD_DIR=$build
fail() { echo "FAIL: $*"; exit 1; }
case_file="$work/run.case"
sed -e 's/end_time: 0.1/end_time: 0.012/' -e 's/coupling { max_dt: 0.0004 }/coupling { max_dt: 0.0004 checkpoint_every: 10 }/' \
  "$root/cases/water_entry_rigid_half_buoyant_coarse.case" >"$case_file"
grep -q checkpoint_every "$case_file" || fail "case not edited"
"$root/scripts/run" "$case_file" --output "$work/full" --no-build >"$work/full.txt" 2>&1 || { cat "$work/full.txt"; fail "the run failed"; }
mkdir -p "$work/damaged"
cp "$work/full/"checkpoint_*.h5 "$work/damaged/"
fluid20="$work/damaged/checkpoint_fluid_00000020.h5"
size=$(stat -c %s "$fluid20")
head -c 4096 /dev/urandom | dd of="$fluid20" bs=1 seek=$((size / 2)) conv=notrunc status=none
coupler30="$work/damaged/checkpoint_coupler_00000030.h5"
truncate -s $(( $(stat -c %s "$coupler30") / 2 )) "$coupler30"

"$build/bin/fluid_mps" --case "$case_file" --output "$work/direct" --restart "$work/damaged" --restart-step 20 \
  >"$work/direct.txt" 2>&1 && fail "the fluid loaded a damaged restart file"
[ "$(wc -l <"$work/direct.txt")" -le 2 ] || { cat "$work/direct.txt"; fail "more than one line of error"; }
grep -qE "^fluid_mps: error: $fluid20: (checksum mismatch \(the file is damaged\)|not a readable restart file|dataset .*)" "$work/direct.txt" ||
  { cat "$work/direct.txt"; fail "the damaged file is not named"; }

"$root/scripts/run" "$case_file" --output "$work/resumed" --restart "$work/damaged" --no-build >"$work/resumed.txt" 2>&1 ||
  { cat "$work/resumed.txt"; fail "the resumed run failed"; }
grep -q "coupler: passing over step 30: $coupler30" "$work/resumed.txt" || { cat "$work/resumed.txt"; fail "step 30 not passed over"; }
grep -q "coupler: passing over step 20: $fluid20" "$work/resumed.txt" || { cat "$work/resumed.txt"; fail "step 20 not passed over"; }
grep -q "resuming from step 10" "$work/resumed.txt" || fail "not resumed from step 10"
for series in fluid_series.csv structure_series.csv; do
  [ "$(tail -n 1 "$work/full/$series")" = "$(tail -n 1 "$work/resumed/$series")" ] || fail "$series: final rows differ"
done
# Another case's restart files (here the same case renamed): refused in one line naming the
# case that wrote them, before any process starts.
sed 's/^name: "[^"]*"/name: "another_case"/' "$case_file" >"$work/another.case"
grep -q '^name: "another_case"' "$work/another.case" || fail "the other case was not made"
"$root/scripts/run" "$work/another.case" --output "$work/another" --restart "$work/full" --no-build >"$work/another.txt" 2>&1 &&
  fail "another case resumed from this one's restart files"
grep -q "its restart files were written by case 'water_entry_rigid_half_buoyant_coarse', not by this case 'another_case'" "$work/another.txt" ||
  { cat "$work/another.txt"; fail "the other case's restart files are not refused naming the case"; }
[ ! -e "$work/another/fluid_mps.log" ] || fail "a solver started on another case's restart files"
echo "PASS: damaged restart files refused naming them; resumed from the newest valid set, same end; another case's refused naming its case"
rm -rf "$work"
