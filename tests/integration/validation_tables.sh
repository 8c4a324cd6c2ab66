#!/usr/bin/env bash
# The tables docs/validation.md marks as scripts/report's are what scripts/report writes for
# today's build: the four coarse water entries are run (two threads, as the document's figures)
# and reported, and every row between `<!-- scripts/report: coarse water entries -->` and
# `<!-- end -->` must be a row of the new report, and every run's row of the report in the
# document. A change that moves a figure fails here until the document is regenerated.
. "$(dirname "$0")/script_test.sh" "$1"
export OMP_NUM_THREADS=2
doc=$root/docs/validation.md
rows=$(sed -n '/<!-- scripts\/report: coarse water entries -->/,/<!-- end -->/p' "$doc" | grep '^| water_entry')
[ "$(wc -l <<<"$rows")" -eq 4 ] || fail "docs/validation.md: no block of four coarse-entry rows"
runs=()
for name in water_entry_elastic_e01_frame_coarse water_entry_elastic_e1_frame_coarse \
  water_entry_rigid_half_buoyant_coarse water_entry_rigid_neutral_buoyant_coarse; do
  "$root/scripts/run" "$name" --output "$work/$name" --no-build >"$work/$name.txt" 2>&1 ||
    { cat "$work/$name.txt"; fail "$name did not run"; }
  runs+=("$work/$name")
done
/usr/bin/python3 "$root/scripts/report.py" "${runs[@]}" --to "$work/report" >/dev/null || fail "scripts/report failed"
report=$work/report/report.md
while IFS= read -r row; do
  grep -qxF "$row" "$report" || {
    echo "docs/validation.md: $row"
    echo "scripts/report:     $(grep -F "$(cut -d'|' -f2 <<<"$row")" "$report" | head -n 1)"
    fail "the document's row is not what scripts/report writes today (regenerate the block)"
  }
done <<<"$rows"
echo "PASS: docs/validation.md's coarse-entry rows are scripts/report's for this build"
rm -rf "$work"
