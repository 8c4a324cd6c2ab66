#!/usr/bin/env bash
# Faults around scripts/run, on the stand-in chain (coupler + hydrostatic_fluid + structure_rigid):
# a second run into a busy output folder is refused before it touches anything; a stopped
# (SIGSTOP) structure, a stopped coupler (and one continued after the solvers left), a solver
# that exits at once, a solver killed by SIGKILL and one that exits with an empty log each end
# the run with the right process named once, within a bounded time, and no process of the run
# left behind; an unreadable case, a FIFO for a case and an unwritable output folder are each
# refused in one line.
set -u
build=$1
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
export MPSFEM_BUILD_DIR=$build
fail() { echo "FAIL: $*"; pkill -KILL -f "$work" 2>/dev/null; exit 1; }
long="$root/tests/cases/standin_long.case"
wait_joined() {  # wait_joined DIR: until the coupler says both participants joined
  for _ in $(seq 300); do grep -q " joined on " "$1/coupler.log" 2>/dev/null && return 0; sleep 0.02; done
  fail "$1: the participants never joined"
}
no_process_left() {
  sleep 0.2
  if pgrep -f "$1" >/dev/null; then pgrep -af "$1"; fail "$2: processes left running"; fi
}
ends_within() {  # ends_within SECONDS PID: waits for the background run, exit code in $code
  local start=$SECONDS
  while kill -0 "$2" 2>/dev/null; do
    [ $((SECONDS - start)) -le "$1" ] || fail "scripts/run still running after $1 s"
    sleep 0.1
  done
  wait "$2"; code=$?
  took=$((SECONDS - start))
}

# 1. Two runs into one folder: the second is refused at once; the first run's files are untouched.
"$root/scripts/run" "$long" --output "$work/busy" --no-build >"$work/first.txt" 2>&1 &
first=$!
wait_joined "$work/busy"
before=$(cd "$work/busy" && md5sum input.case coupler.log hydrostatic_fluid.log structure_rigid.log)
start=$(date +%s%N)
"$root/scripts/run" "$root/tests/cases/standin_held.case" --output "$work/busy" --no-build >"$work/second.txt" 2>&1 &&
  fail "a second run into a busy folder exited 0"
took_ms=$(( ($(date +%s%N) - start) / 1000000 ))
grep -q "$work/busy is in use by another run (pid $first" "$work/second.txt" || { cat "$work/second.txt"; fail "the second run is not refused naming the first"; }
[ "$took_ms" -lt 2000 ] || fail "refusing took $took_ms ms"
after=$(cd "$work/busy" && md5sum input.case coupler.log hydrostatic_fluid.log structure_rigid.log)
[ "$before" = "$after" ] || fail "the second run touched the first run's files"
[ "$(pgrep -fc "structure_rigid --case .*standin_held.case --output $work/busy")" -eq 0 ] || fail "the second run started a solver"
kill -TERM "$first"; ends_within 10 "$first"
no_process_left "$work/busy" "two runs"
echo "ok: a second run into a busy folder refused in $took_ms ms, the first untouched"

# 2, 3. A stopped (SIGSTOP) structure is found silent by the coupler after 3 s, a stopped
#    coupler by the solvers: the run ends naming the stopped process, which SIGTERM cannot reach
#    and the SIGKILL after the grace periods ends.
stopped() {  # stopped PROCESS
  local out="$work/stopped_$1" run
  "$root/scripts/run" "$long" --output "$out" --no-build >"$out.txt" 2>&1 &
  run=$!
  wait_joined "$out"
  kill -STOP "$(pgrep -f "$1 --case .* --output $out")"
  ends_within 30 "$run"
  [ "$code" -eq 1 ] || fail "stopped $1: exit $code"
  grep -q "FAILED: $1 failed first" "$out.txt" || { cat "$out.txt"; fail "the stopped $1 is not named"; }
  no_process_left "$out" "stopped $1"
  echo "ok: a stopped $1 named, the run over in $took s"
}
stopped structure_rigid
grep -q "^failed: structure_rigid$" "$work/stopped_structure_rigid/coupler_verdict.txt" || fail "no verdict naming structure_rigid"
stopped coupler  # its verdict still says running: the solvers' logs say they lost it

# 3b. A coupler stopped until both solvers have left, then continued (SIGCONT): it names itself
#     in its verdict, and the run names it, not the solver it then finds gone.
out=$work/continued
"$root/scripts/run" "$long" --output "$out" --no-build >"$out.txt" 2>&1 &
run=$!
wait_joined "$out"
# Stepping, past the welcomes (for which a participant waits the connect timeout, 30 s).
for _ in $(seq 300); do [ "$(wc -l <"$out/coupler_series.csv" 2>/dev/null || echo 0)" -gt 10 ] && break; sleep 0.02; done
coupler=$(pgrep -f "coupler --case .* --output $out")
kill -STOP "$coupler"
for _ in $(seq 100); do pgrep -f "(hydrostatic_fluid|structure_rigid) --case .* --output $out" >/dev/null || break; sleep 0.1; done
kill -CONT "$coupler"
ends_within 15 "$run"
grep -q "^failed: coupler$" "$out/coupler_verdict.txt" || { cat "$out/coupler_verdict.txt"; fail "the continued coupler's verdict does not name it"; }
grep -q "FAILED: coupler failed first" "$out.txt" || { cat "$out.txt"; fail "the continued coupler is not named"; }
echo "ok: a coupler stopped and continued names itself, the run over in $took s"

# 4. A solver that exits at once (here `true`, exit 0) is reported at once, before any timeout.
sed 's/solver: "hydrostatic_fluid"/solver: "true"/' "$long" >"$work/true.case"
"$root/scripts/run" "$work/true.case" --output "$work/true" --no-build >"$work/true.txt" 2>&1 &
run=$!
ends_within 8 "$run"
[ "$code" -eq 1 ] || fail "a solver that exits at once: exit $code"
grep -q "scripts/run: true exited with 0 before joining the coupler" "$work/true.txt" || { cat "$work/true.txt"; fail "the early exit is not reported"; }
grep -q "FAILED: true failed first" "$work/true.txt" || fail "true is not named"
no_process_left "$work/true" "early exit"
echo "ok: a solver exiting at once reported, the run over in $took s"
# 5. Files the run cannot use, each refused in one line that says why, before anything starts:
#    a case others cannot read, a case that is a FIFO (which would block the reader), an output
#    folder the user cannot write. As root, the run is made as user nobody (setpriv).
as_user() { if [ "$(id -u)" -eq 0 ]; then setpriv --reuid=65534 --regid=65534 --clear-groups "$@"; else "$@"; fi; }
refused() {  # refused NAME EXPECTED COMMAND...: COMMAND exits 2 or 1 (timeout's 124 if it hangs), saying EXPECTED
  local name=$1 expected=$2; shift 2
  "$@" >"$work/$name.txt" 2>&1; code=$?
  [ "$code" -eq 1 ] || [ "$code" -eq 2 ] || { cat "$work/$name.txt"; fail "$name: exit $code"; }
  [ "$(wc -l <"$work/$name.txt")" -eq 1 ] || { cat "$work/$name.txt"; fail "$name: not one line"; }
  grep -qF "$expected" "$work/$name.txt" || { cat "$work/$name.txt"; fail "$name: no '$expected'"; }
  echo "ok: $name: $(cat "$work/$name.txt")"
}
mkfifo "$work/fifo.case"
refused fifo_case "case file $work/fifo.case is not a regular file" \
  timeout 5 "$root/scripts/run" "$work/fifo.case" --output "$work/fifo" --no-build
# Permissions bind only a user who is not root: root runs these as nobody, where it can.
if [ "$(id -u)" -eq 0 ] && ! setpriv --reuid=65534 --regid=65534 --clear-groups true 2>/dev/null; then
  echo "SKIP unreadable case, unwritable output: root here cannot run as another user (setpriv refused)"
else
  chmod 755 "$work"
  cp "$long" "$work/secret.case" && chmod 000 "$work/secret.case"
  refused unreadable_case "cannot read case file $work/secret.case: Permission denied" \
    as_user timeout 5 "$root/scripts/run" "$work/secret.case" --output "$work/unreadable" --no-build
  mkdir -p "$work/locked"
  if [ "$(id -u)" -eq 0 ]; then chmod 755 "$work/locked"; else chmod 555 "$work/locked"; fi
  refused unwritable_output "cannot write in the output folder $work/locked: Permission denied" \
    as_user timeout 5 "$root/scripts/run" "$long" --output "$work/locked" --no-build
  [ -z "$(ls -A "$work/locked")" ] || fail "the refused run wrote into the output folder"
  chmod 755 "$work/locked"
fi

# 6. A solver killed by SIGKILL (what the kernel's out-of-memory killer sends) is named with the
#    signal and the likely cause, once, without bash's own "Killed" line; run from a path whose
#    file name (my_structure) is not the name it joins with (structure_rigid), it is named by
#    the name it joined with, as failing first only; no temporary file of an XDMF index is left.
mkdir -p "$work/bin" && ln -s "$build/bin/structure_rigid" "$work/bin/my_structure"
sed "s|solver: \"structure_rigid\"|solver: \"$work/bin/my_structure\"|" "$long" >"$work/renamed.case"
out=$work/killed
"$root/scripts/run" "$work/renamed.case" --output "$out" --no-build >"$out.txt" 2>&1 &
run=$!
wait_joined "$out"
kill -KILL "$(pgrep -f "my_structure --case .* --output $out")"
ends_within 10 "$run"
[ "$code" -eq 1 ] || fail "killed structure: exit $code"
said=$(tail -n +2 "$out.txt")  # after the line that lists what runs
grep -q "^scripts/run: structure_rigid was killed by SIGKILL (likely the kernel's out-of-memory killer: see 'dmesg | grep -i oom'" <<<"$said" ||
  { cat "$out.txt"; fail "the SIGKILL is not named"; }
! grep -q "Killed" <<<"$said" || { cat "$out.txt"; fail "bash's own Killed line is shown"; }
[ "$(grep -c "structure_rigid" <<<"$said")" -eq 2 ] || { cat "$out.txt"; fail "the structure is not named exactly twice (killed, failed first)"; }
! grep -q "my_structure" <<<"$said" || { cat "$out.txt"; fail "the structure is named by its file name"; }
grep -q "FAILED: structure_rigid failed first" <<<"$said" || { cat "$out.txt"; fail "the structure is not blamed"; }
ls "$out"/*.tmp >/dev/null 2>&1 && fail "temporary files left: $(ls "$out"/*.tmp)"
no_process_left "$out" "killed structure"
echo "ok: a SIGKILLed structure named once with its signal and the likely cause"

# 7. A solver that exits 3 with an empty log: said plainly, without a disk hint on a disk with room.
printf '#!/bin/sh\nexit 3\n' >"$work/bin/exit3" && chmod +x "$work/bin/exit3"
sed "s|solver: \"hydrostatic_fluid\"|solver: \"$work/bin/exit3\"|" "$long" >"$work/exit3.case"
"$root/scripts/run" "$work/exit3.case" --output "$work/exit3" --no-build >"$work/exit3.txt" 2>&1
grep -q "exit3 exited with 3 before joining the coupler: (its log is empty)$" "$work/exit3.txt" ||
  { cat "$work/exit3.txt"; fail "the empty log is not reported plainly"; }
echo "ok: an empty log reported without a disk hint"
# 8. An output folder 300 characters deep runs (the ipc socket lives in a private runtime
#    folder, not in the output).
deep=$work/$(printf 'd%.0s' $(seq 60))/$(printf 'e%.0s' $(seq 60))/$(printf 'f%.0s' $(seq 60))/$(printf 'g%.0s' $(seq 60))/$(printf 'h%.0s' $(seq 40))
[ ${#deep} -ge 300 ] || fail "the deep path is ${#deep} characters"
"$root/scripts/run" "$root/tests/cases/standin_held.case" --output "$deep" --no-build >"$work/deep.txt" 2>&1 ||
  { cat "$work/deep.txt"; fail "a run into a ${#deep}-character output path failed"; }
[ -s "$deep/structure_series.csv" ] || fail "the deep run wrote no series"
echo "ok: a run into a ${#deep}-character output path"
echo "PASS: busy folder, stopped structure, stopped coupler, continued coupler, early exit, unusable files, SIGKILL, empty log, a 300-character output path"
rm -rf "$work"
