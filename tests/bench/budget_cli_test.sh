#!/usr/bin/env bash
# dodge-budget end to end on the committed golden recording: it creates a missing (nested)
# output directory and writes budget.json there; bad input exits 2 with one line naming the
# file, and leaves no budget.json behind.
#   budget_cli_test.sh DODGE_BUDGET SOURCE_DIR WORK_DIR
set -u
budget=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }

# Generous limits: this checks the program's contract, not the machine (ctest runs in parallel).
printf 'detect_track_p99_ms: 1000\nmpc_p99_ms: 1000\nend_to_end_p99_ms: 1000\nmax_detect_deadline_misses: 100000\nmax_mpc_deadline_misses: 100000\n' > "$work/loose.yaml"
"$budget" --input "$src/tests/golden/data/input" --budgets "$work/loose.yaml" --duration 1 \
  --no-pin --out "$work/a/b" > "$work/run.log" 2>&1 || { cat "$work/run.log"; fail "run exited $?"; }
grep -q '"ok": true' "$work/a/b/budget.json" || fail "no budget.json with ok: true in a new directory"
grep -q '^mpc (on_control)' "$work/run.log" || fail "no table printed"

"$budget" --input "$work/no-such-dir" --out "$work/bad" > "$work/bad.log" 2>&1
rc=$?
[ "$rc" -eq 2 ] || fail "missing input: exit $rc, expected 2"
[ "$(wc -l < "$work/bad.log")" -eq 1 ] || { cat "$work/bad.log"; fail "missing input: not one line"; }
grep -q "no-such-dir" "$work/bad.log" || fail "missing input: the message does not name the path"
[ ! -e "$work/bad/budget.json" ] || fail "missing input left a budget.json"
echo "dodge-budget CLI: ok"
