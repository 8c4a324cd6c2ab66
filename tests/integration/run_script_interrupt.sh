#!/usr/bin/env bash
# SIGTERM to scripts/run (what Ctrl-C sends through its INT trap, and what a batch system sends)
# stops all three processes within 5 s at a step boundary, with a last set of restart files, and
# the outputs written so far are closed and readable (CSV rows, and the HDF5 series opens).
set -u
build=$1
root=$(cd "$(dirname "$0")/../.." && pwd)
out=$(mktemp -d)
# Restart files enabled (but none periodic), so that the stop writes a last consistent set.
sed 's/coupling { max_dt: 0.001 }/coupling { max_dt: 0.001 checkpoint_every: 100000000 }/' \
  "$root/tests/cases/standin_long.case" >"$out/long.case"
MPSFEM_BUILD_DIR=$build "$root/scripts/run" "$out/long.case" --output "$out" --no-build >"$out/run.txt" 2>&1 &
run=$!
for _ in $(seq 200); do
  [ -s "$out/coupler_series.csv" ] && [ "$(wc -l <"$out/coupler_series.csv")" -gt 100 ] && break
  sleep 0.05
done
kill -TERM "$run"
start=$(date +%s%N)
wait "$run"; code=$?
took_ms=$(( ($(date +%s%N) - start) / 1000000 ))
cat "$out/run.txt"
[ "$code" -ne 0 ] || { echo "FAIL: scripts/run exited 0 after SIGTERM"; exit 1; }
[ "$took_ms" -lt 5000 ] || { echo "FAIL: took $took_ms ms"; exit 1; }
if pgrep -f "$out" >/dev/null; then echo "FAIL: processes left running"; exit 1; fi
rows=$(($(wc -l <"$out/coupler_series.csv") - 1))
[ "$rows" -gt 100 ] || { echo "FAIL: only $rows coupler rows"; exit 1; }
/usr/bin/python3 - "$out" <<'PY' || { echo "FAIL: an HDF5 output does not open"; exit 1; }
import sys, h5py
for name in ("coupler.h5", "structure.h5"):
    with h5py.File(sys.argv[1] + "/" + name, "r") as f:
        assert f["series/t"].shape[0] > 0, name
PY
step=$(ls "$out" | sed -n 's/^checkpoint_coupler_\([0-9]*\)\.h5$/\1/p')
[ -n "$step" ] && [ -f "$out/checkpoint_fluid_$step.h5" ] && [ -f "$out/checkpoint_structure_$step.h5" ] ||
  { ls "$out"; echo "FAIL: no consistent final restart files"; exit 1; }
echo "PASS: stopped in $took_ms ms with $rows coupler rows, outputs readable, restart files at step $((10#$step))"
rm -rf "$out"
