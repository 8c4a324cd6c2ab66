#!/usr/bin/env bash
# The Python structure participant (examples/python_structure) against structure_rigid: the same
# equations, so on the same case and fluid the body's series agree to rounding (asserted within
# 1e-9 of each column's largest magnitude; the CSVs carry 12 digits). Four runs each: the
# hydrostatic stand-in (where the body also rises at g, v = g t within 1%), the same over tcp
# with the run's CURVE keys, the same with the
# implicit scheme (the Python side's repeats), and fluid_mps's coarse water entry through the
# slam (to 0.02 s), also in a swayed, heaved and rolled tank.
. "$(dirname "$0")/script_test.sh" "$1"
pair() {  # pair NAME CASE [ARGS...]: runs CASE with structure_rigid and with python_structure
  local name=$1 case=$2
  shift 2
  for solver in structure_rigid python_structure; do
    sed "s/solver: \"structure_rigid\"/solver: \"$solver\"/" "$case" >"$work/$name.$solver.case"
    "$root/scripts/run" "$work/$name.$solver.case" --output "$work/$name.$solver" --no-build "$@" \
      >"$work/$name.$solver.txt" 2>&1 || { cat "$work/$name.$solver.txt"; fail "$name with $solver failed"; }
  done
  grep -q "python_structure: profile: " "$work/$name.python_structure.txt" || fail "$name: no profile line of the Python participant"
  /usr/bin/python3 - "$work/$name.structure_rigid/structure_series.csv" \
    "$work/$name.python_structure/structure_series.csv" "$name" <<'PY' || fail "$name: the series differ"
import csv, sys
cpp, py = (list(csv.DictReader(open(p))) for p in sys.argv[1:3])
assert len(cpp) == len(py) and len(cpp) > 10, (len(cpp), len(py))
for column in py[0]:
    a = [float(r[column]) for r in cpp]
    b = [float(r[column]) for r in py]
    scale = max(max(map(abs, a)), 1e-300)
    worst = max(abs(x - y) for x, y in zip(a, b)) / scale
    assert worst <= 1e-9, f"{column}: relative difference {worst:.3g}"
    print(f"{sys.argv[3]}: {column} agrees to {worst:.2g}")
if sys.argv[3].startswith("archimedes"):  # net force m g upward, to the surface's discretization
    t, vy = float(py[-1]["t"]), float(py[-1]["vy"])
    assert abs(t - 0.1) < 1e-9 and abs(vy - 9.81 * t) < 0.01 * 9.81 * t, (t, vy)
PY
}
pair archimedes "$root/cases/archimedes_standin.case"
# Over tcp, where scripts/run gives every process the run's CURVE keys (pyzmq's CURVE here).
pair archimedes_tcp "$root/cases/archimedes_standin.case" --endpoint "tcp://127.0.0.1:$((20000 + $$ % 20000))"
sed 's/^coupling { max_dt: 0.0005 }/coupling { max_dt: 0.0005 scheme: IMPLICIT }/' \
  "$root/cases/archimedes_standin.case" >"$work/implicit.case"
grep -q "scheme: IMPLICIT" "$work/implicit.case" || fail "the implicit case was not made"
pair archimedes_implicit "$work/implicit.case"
sed -e 's/solver: "python_structure".*/solver: "structure_rigid"/' -e 's/^end_time: .*/end_time: 0.02/' \
  "$root/examples/python_structure/water_entry.case" >"$work/entry.case"
pair water_entry "$work/entry.case"
# In a swayed, heaved and rolled tank, the body free in x and rotation: the frame's uniform,
# Euler, Coriolis and centrifugal forces and the Euler moment on both sides.
sed -e 's/ fix_x: true fix_rotation: true//' -e 's/^end_time: .*/end_time: 0.02\ntank_motion { sway { amplitude: 0.005 period: 0.2 } heave { amplitude: 0.003 period: 0.25 phase: 30 } roll { amplitude: 2 period: 0.2 } roll_center { x: 0 y: 0.3 } }/' \
  "$work/entry.case" >"$work/moving_tank.case"
grep -q "^tank_motion" "$work/moving_tank.case" && ! grep -q "fix_x" "$work/moving_tank.case" ||
  fail "the moving-tank case was not made"
pair moving_tank "$work/moving_tank.case"
echo "PASS: the Python participant moves the body as structure_rigid does (stand-in, implicit, fluid_mps, moving tank)"
rm -rf "$work"
