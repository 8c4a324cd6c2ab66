#!/usr/bin/env bash
# A run started while another run's fluid_mps is on the machine says so and runs its threads
# with passive waiting (OMP_WAIT_POLICY=PASSIVE, read from its fluid_mps's environment): two
# runs whose OpenMP threads both spin took 4.4 times as long as one after the other.
set -u
build=$1
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
export MPSFEM_BUILD_DIR=$build
unset OMP_WAIT_POLICY
fail() { echo "FAIL: $*"; kill "${first:-}" 2>/dev/null; exit 1; }
sed -e 's/^end_time: .*/end_time: 0.04/' -e 's/^name: .*/name: "first"/' \
  "$root/cases/water_entry_rigid_half_buoyant_coarse.case" >"$work/first.case"
sed -e 's/^end_time: .*/end_time: 0.01/' -e 's/^name: .*/name: "second"/' \
  "$root/cases/water_entry_rigid_half_buoyant_coarse.case" >"$work/second.case"
"$root/scripts/run" "$work/first.case" --output "$work/first" --no-build >"$work/first.txt" 2>&1 &
first=$!
for _ in $(seq 200); do pgrep -f "fluid_mps --case $work/first.case" >/dev/null && break; sleep 0.05; done
pgrep -f "fluid_mps --case $work/first.case" >/dev/null || fail "the first run's fluid_mps did not start"
"$root/scripts/run" "$work/second.case" --output "$work/second" --no-build >"$work/second.txt" 2>&1 &
second=$!
policy=""
for _ in $(seq 200); do
  pid=$(pgrep -f "fluid_mps --case $work/second.case" | head -n 1)
  [ -n "$pid" ] && policy=$(tr '\0' '\n' <"/proc/$pid/environ" | grep '^OMP_WAIT_POLICY=') && break
  sleep 0.05
done
wait $second || { cat "$work/second.txt"; fail "the second run failed"; }
wait $first || { cat "$work/first.txt"; fail "the first run failed"; }
[ "$policy" = "OMP_WAIT_POLICY=PASSIVE" ] || fail "the second run's fluid_mps has '${policy:-no OMP_WAIT_POLICY}'"
grep -q "another run's fluid_mps is running (pid [0-9]" "$work/second.txt" || { cat "$work/second.txt"; fail "the second run did not say why"; }
echo "PASS: a run beside another run's fluid waits passively and says so"
rm -rf "$work"
