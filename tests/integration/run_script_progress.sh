#!/usr/bin/env bash
# What scripts/run shows while a run goes: on a terminal (script(1) gives it a pseudo-terminal)
# one progress line rewritten in place (carriage returns, no new lines), with the simulated
# time against the end time, percent, steps, dt, coupling iterations, wall time and an ETA;
# into a file plain lines instead; and at the end the profile lines of the processes. The run is
# the held stand-in (hydrostatic_fluid and structure_rigid, dt 1 ms fixed), so the line's numbers
# are exact: t = steps x 1 ms, and percent = 100 t / 9 s. (9,000 steps, a few seconds: with
# 3,000 a loaded machine once polled only twice while they ran, and with 9,000 so did the
# suite's start on 2026-12-19; two updates still show one rewritten in place.)
set -u
build=$1
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
export MPSFEM_BUILD_DIR=$build MPSFEM_PROGRESS_SECONDS=0  # a line at every poll, not every second
fail() { echo "FAIL: $*"; exit 1; }
sed -e 's/^name: .*/name: "standin_progress"/' -e 's/^end_time: .*/end_time: 9/' \
  "$root/tests/cases/standin_held.case" >"$work/progress.case"

# On a terminal.
script -qec "'$root/scripts/run' '$work/progress.case' --output '$work/tty' --no-build" /dev/null \
  >"$work/tty.txt" 2>&1 </dev/null || { cat "$work/tty.txt"; fail "the run on a terminal failed"; }
/usr/bin/python3 - "$work/tty.txt" "$work/tty/coupler_series.csv" <<'PY' || fail "the terminal's progress line"
import re, sys
text = open(sys.argv[1], newline="").read()
line = re.compile(r"t (\S+) / 9 s \((\S+)%\)  step (\d+)  dt 1\.00e-03 s  1 it  wall (\d+):(\d\d)(  ETA \d+:\d\d)?")
updates = [u for u in re.split(r"[\r\n]", text) if u.startswith("t ")]
assert len(updates) >= 2, f"{len(updates)} progress updates"  # one rewrite in place at least
for u in updates:
    m = line.fullmatch(u.replace("\x1b[K", ""))
    assert m, f"not a progress line: {u!r}"
    t, percent, steps = float(m[1]), float(m[2]), int(m[3])
    assert abs(t - steps * 1e-3) < 1e-6 * max(t, 1e-3), (t, steps)         # t = steps x dt
    assert abs(percent - 100 * t / 9) <= 0.05 + 1e-3 * percent, (percent, t)  # to the printed 0.1%
assert any("ETA" in u for u in updates), "no update has an ETA"
# In place: every update but the last is followed by a carriage return, not a new line.
assert text.count("\r" + "t ") >= len(updates) - 1 and "\nt " not in text.replace("\r\n", "\n\r"), "updates on new lines"
rows = sum(1 for _ in open(sys.argv[2])) - 1
assert rows == 9000, rows
assert int(line.fullmatch(updates[-1].replace("\x1b[K", ""))[3]) <= rows
for process in ("coupler", "structure_rigid"):
    assert re.search(rf"^  {process}: profile: .* wall over 9000 ", text, re.M), f"no {process} profile line"
assert re.search(r": progress finished; results in", text), "no closing line"
PY

# Into a file: plain lines, no carriage return, the same numbers.
"$root/scripts/run" "$work/progress.case" --output "$work/file" --no-build >"$work/file.txt" 2>&1 ||
  { cat "$work/file.txt"; fail "the run into a file failed"; }
grep -q $'\r' "$work/file.txt" && fail "carriage returns in the file's output"
grep -Eq '^scripts/run: t [0-9.e+-]+ / 9 s \([0-9.]+%\)  step [0-9]+  dt 1\.00e-03 s' "$work/file.txt" ||
  { cat "$work/file.txt"; fail "no plain progress line in the file"; }
grep -q '^  coupler: profile: ' "$work/file.txt" || fail "no profile summary in the file"
echo "PASS: progress line in place on a terminal, plain lines into a file, profile summary"
rm -rf "$work"
