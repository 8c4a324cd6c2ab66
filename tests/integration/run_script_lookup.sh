#!/usr/bin/env bash
# How scripts/run finds what a user names: a bare case name is a case of cases/; a solver name is
# looked up in the build's bin/ and then on PATH; a solver given as a path is run as it is; a
# solver found nowhere stops the run before anything starts, naming it. Each run is the exact
# hydrostatic stand-in (archimedes_standin, 0.1 s), whose body rises at g: v = g t.
. "$(dirname "$0")/script_test.sh" "$1"
rises_at_g() {  # rises_at_g OUTPUT: the last row's vy is g t within 1%
  /usr/bin/python3 - "$1/structure_series.csv" <<'PY' || fail "$1: the body does not rise at g"
import csv, sys
row = list(csv.DictReader(open(sys.argv[1])))[-1]
t, vy = float(row["t"]), float(row["vy"])
assert abs(t - 0.1) < 1e-9 and abs(vy - 9.81 * t) < 0.01 * 9.81 * t, (t, vy)
PY
}

# A bare name.
"$root/scripts/run" archimedes_standin --output "$work/bare" --no-build >"$work/bare.txt" 2>&1 ||
  { cat "$work/bare.txt"; fail "scripts/run archimedes_standin failed"; }
cmp -s "$root/cases/archimedes_standin.case" "$work/bare/input.case" || fail "the bare name did not run cases/archimedes_standin.case"
rises_at_g "$work/bare"

# On PATH: a fluid solver under a name that only a folder on PATH holds.
mkdir -p "$work/path"
ln -s "$build/bin/hydrostatic_fluid" "$work/path/mpsfem_path_fluid"
sed 's/solver: "hydrostatic_fluid"/solver: "mpsfem_path_fluid"/' "$root/cases/archimedes_standin.case" >"$work/on_path.case"
PATH="$work/path:$PATH" "$root/scripts/run" "$work/on_path.case" --output "$work/on_path" --no-build >"$work/on_path.txt" 2>&1 ||
  { cat "$work/on_path.txt"; fail "a solver on PATH was not found"; }
[ -f "$work/on_path/mpsfem_path_fluid.log" ] || fail "no log of the solver found on PATH"
rises_at_g "$work/on_path"

# As a path.
sed "s#solver: \"hydrostatic_fluid\"#solver: \"$build/bin/hydrostatic_fluid\"#" "$root/cases/archimedes_standin.case" >"$work/as_path.case"
"$root/scripts/run" "$work/as_path.case" --output "$work/as_path" --no-build >"$work/as_path.txt" 2>&1 ||
  { cat "$work/as_path.txt"; fail "a solver given as a path did not run"; }
rises_at_g "$work/as_path"

# Nowhere: refused at once, naming the solver, and no process left.
sed 's/solver: "hydrostatic_fluid"/solver: "mpsfem_no_such_solver"/' "$root/cases/archimedes_standin.case" >"$work/missing.case"
"$root/scripts/run" "$work/missing.case" --output "$work/missing" --no-build >"$work/missing.txt" 2>&1 && fail "a missing solver ran"
grep -q "solver mpsfem_no_such_solver not found" "$work/missing.txt" || { cat "$work/missing.txt"; fail "the missing solver is not named"; }
sleep 0.2
if pgrep -f "$work/missing" >/dev/null; then pgrep -af "$work/missing"; fail "processes left running"; fi
echo "PASS: bare case name, solver on PATH, solver as a path, missing solver named"
rm -rf "$work"
