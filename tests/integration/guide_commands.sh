#!/usr/bin/env bash
# Every command of docs/guide/, run as written: the pages in order, each page's `$ ` lines in a
# shell of their own, in a fresh folder that looks like a plain clone from the inside (its
# scripts/, cases/, examples/ and docs/ are the repository's, its build/ the suite's), so that
# `scripts/run` writes into that folder's out/. A command that fails, or a file that a `# makes:`
# line names and the commands did not make, fails the test naming the page and the line.
. "$(dirname "$0")/script_test.sh" "$1"
for d in scripts cases examples docs; do ln -s "$root/$d" "$work/$d"; done
ln -s "$build" "$work/build"
pages=("$root"/docs/guide/[0-9]*.md)
[ ${#pages[@]} -ge 7 ] || fail "docs/guide has ${#pages[@]} numbered pages, not the 7 of its index"
commands=0
for page in "${pages[@]}"; do
  name=$(basename "$page")
  script="$work/$name.sh"
  echo "cd '$work'; fail() { echo \"FAIL: $name: \$*\"; exit 1; }" >"$script"
  while IFS= read -r line; do
    case "$line" in
      '$ '*'&') echo "${line#\$ }" >>"$script"; commands=$((commands + 1)) ;;
      '$ '*)
        cmd=${line#\$ }
        printf '{ %s\n} >>%q 2>&1 || fail %q\n' "$cmd" "$work/$name.log" "$cmd" >>"$script"
        commands=$((commands + 1)) ;;
      '# makes: '*)
        for f in ${line#\# makes: }; do printf '[ -e %q ] || fail %q\n' "$f" "no $f" >>"$script"; done ;;
    esac
  done <"$page"
  MPSFEM_PROGRESS_SECONDS=600 bash "$script" || { tail -n 20 "$work/$name.log" 2>/dev/null; exit 1; }
  echo "ok: $name"
done
[ "$commands" -ge 20 ] || fail "only $commands commands found in docs/guide"
echo "PASS: the $commands commands of docs/guide ran as written and made what the pages say"
rm -rf "$work"
