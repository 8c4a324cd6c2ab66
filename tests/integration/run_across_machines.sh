#!/usr/bin/env bash
# A run across two machines as scripts/run makes it: the coupler on one (`--only coupler`), the
# two solvers on the other (`--only fluid`, `--only structure`), over tcp with one key folder
# (made first, as a user copies it to each machine; a participant without it stops). The machines are two network namespaces joined by a veth
# pair, made here; where namespaces cannot be made (no root, no ip), the same over tcp on
# 127.0.0.1, saying so. The structure's series is bit for bit that of the run on one machine
# over its private ipc socket, and the keys' folder and the secrets are private.
. "$(dirname "$0")/script_test.sh" "$1"
case_file=$root/tests/cases/standin_free.case
run() {  # run OUT [ARGS...]: scripts/run of the case, its output kept in OUT.txt
  local out=$1; shift
  "$root/scripts/run" "$case_file" --no-build --output "$out" "$@" >"$out.txt" 2>&1
}
run "$work/local" || { cat "$work/local.txt"; fail "the run on one machine failed"; }

a=mpsfem_a_$$ b=mpsfem_b_$$
in_a=() in_b=()
host=127.0.0.1
cleanup() { ip netns del "$a" 2>/dev/null; ip netns del "$b" 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
if ip netns add "$a" 2>/dev/null && ip netns add "$b" 2>/dev/null &&
   ip link add "veth_a$$" netns "$a" type veth peer name "veth_b$$" netns "$b" 2>/dev/null; then
  ip -n "$a" addr add 10.231.0.1/24 dev "veth_a$$" && ip -n "$b" addr add 10.231.0.2/24 dev "veth_b$$" &&
    ip -n "$a" link set "veth_a$$" up && ip -n "$b" link set "veth_b$$" up &&
    ip -n "$a" link set lo up && ip -n "$b" link set lo up || fail "cannot set up the veth pair"
  in_a=(ip netns exec "$a") in_b=(ip netns exec "$b")
  host=10.231.0.1
  echo "two network namespaces, $a (coupler, $host) and $b (solvers, 10.231.0.2)"
else
  echo "SKIP namespaces: this test cannot make network namespaces ($(id -un), ip netns add refused); over tcp on 127.0.0.1 instead"
  ip netns del "$a" 2>/dev/null
fi
endpoint=tcp://$host:$((20000 + $$ % 20000))
keys=$work/keys
# A participant alone makes no keys of its own: without the folder it stops, naming the file.
"$root/scripts/run" "$case_file" --no-build --output "$work/keyless" --only fluid \
  --endpoint "$endpoint" --keys "$keys" >"$work/keyless.txt" 2>&1 && fail "a participant ran without the run's keys"
grep -q "$keys/fluid.secret: cannot read the key" "$work/keyless/hydrostatic_fluid.log" ||
  { cat "$work/keyless.txt" "$work/keyless/hydrostatic_fluid.log"; fail "the missing key is not named"; }
"$build/bin/coupler" --make-keys "$keys" || fail "coupler --make-keys failed"
"${in_a[@]}" "$root/scripts/run" "$case_file" --no-build --output "$work/coupler" --only coupler \
  --endpoint "$endpoint" --keys "$keys" >"$work/coupler.txt" 2>&1 &
coupler=$!
"${in_b[@]}" "$root/scripts/run" "$case_file" --no-build --output "$work/fluid" --only fluid \
  --endpoint "$endpoint" --keys "$keys" >"$work/fluid.txt" 2>&1 &
fluid=$!
"${in_b[@]}" "$root/scripts/run" "$case_file" --no-build --output "$work/structure" --only structure \
  --endpoint "$endpoint" --keys "$keys" >"$work/structure.txt" 2>&1 &
structure=$!
for p in coupler fluid structure; do
  wait "${!p}" || { cat "$work"/*.txt; fail "scripts/run --only $p failed"; }
done
grep -q "hydrostatic_fluid and structure_rigid joined on $endpoint" "$work/coupler/coupler.log" ||
  fail "the coupler's log does not say the solvers joined on $endpoint"
[ ! -e "$work/fluid/structure_series.csv" ] && [ ! -e "$work/structure/coupler.log" ] ||
  fail "--only ran more than its part"
cmp "$work/local/structure_series.csv" "$work/structure/structure_series.csv" ||
  fail "the structure's series across machines differs from the run on one machine"
[ "$(stat -c %a "$keys")" = 700 ] || fail "the key folder is not private"
for h in coupler fluid structure; do
  [ "$(stat -c %a "$keys/$h.secret")" = 600 ] || fail "$h.secret is readable by others"
done
echo "PASS: the run across machines over $endpoint matches the run on one machine bit for bit"
