#!/usr/bin/env bash
# A run keeps its scripts/run when the file is rewritten in place under it (an editor, a script
# that edits it): bash reads a script as it executes, and before scripts/run was one block such
# an edit mid-run made the running copy execute the new file's bytes from the old offset
# (syntax errors, a lost monitor; seen in a real run). A file replaced by a new one (git) was
# safe already: bash keeps the old one open. A copy of scripts/run runs the held stand-in for
# 3 s; its file is rewritten in place while it runs.
. "$(dirname "$0")/script_test.sh" "$1"
mkdir -p "$work/scripts"
cp "$root/scripts/run" "$work/scripts/run"
sed -e 's/^end_time: .*/end_time: 3/' "$root/tests/cases/standin_held.case" >"$work/held.case"
"$work/scripts/run" "$work/held.case" --output "$work/out" --no-build >"$work/run.txt" 2>&1 &
pid=$!
for _ in $(seq 100); do [ -s "$work/out/coupler_series.csv" ] && break; sleep 0.1; done
{ echo '#!/usr/bin/env bash'; for _ in $(seq 400); do echo 'echo "edited: this line must never run" >&2; exit 3'; done; } >"$work/scripts/run"
wait $pid
code=$?
[ $code -eq 0 ] || { cat "$work/run.txt"; fail "the run exited with $code after its script was rewritten in place"; }
grep -q "edited" "$work/run.txt" && { cat "$work/run.txt"; fail "the running script read the rewritten file"; }
echo "PASS: a run finishes with its own script when scripts/run is rewritten under it"
rm -rf "$work"
