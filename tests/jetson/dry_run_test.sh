#!/usr/bin/env bash
# dodge-onboard --dry-run against the fake drone (dodge-fake-bebop on 127.0.0.1) and a recorded
# sequence; then the binary log back into the replay layout with dodge-log-export.
#   dry_run_test.sh BIN_DIR WORK_DIR
set -euo pipefail
bin=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
"$bin/make_test_sequence" "$work/seq" 120
"$bin/dodge-fake-bebop" --address 127.0.0.1 --discovery-port 0 --duration 30 >"$work/fake.txt" &
fake=$!
trap 'kill $fake 2>/dev/null || true' EXIT
for _ in $(seq 100); do grep -q "discovery on" "$work/fake.txt" && break; sleep 0.05; done
port=$(sed -n 's/.*discovery on 127.0.0.1:\([0-9]*\),.*/\1/p' "$work/fake.txt")
[ -n "$port" ] || { echo "dry_run_test: the fake drone did not start"; exit 1; }
cat >"$work/params.yaml" <<YAML
onboard:
  link_bind: 127.0.0.1
  d2c_port: 0
  pose_bind: 127.0.0.1
  pose_port: 0
mpc:
  collision_probability: 0.03
YAML
# A typo in a pipeline section must stop dodge-onboard before it touches the drone.
sed 's/^mpc:/mcp:/' "$work/params.yaml" >"$work/typo.yaml"
if "$bin/dodge-onboard" --params "$work/typo.yaml" --goal 3,0,1 --dry-run --replay "$work/seq" \
     >"$work/typo.txt" 2>&1; then
  echo "dry_run_test: a parameter file with an unknown section was accepted"; exit 1
fi
grep -q "typo.yaml.*mcp" "$work/typo.txt" || { echo "dry_run_test: unclear error:"; cat "$work/typo.txt"; exit 1; }
set +e
"$bin/dodge-onboard" --params "$work/params.yaml" --goal 3,0,1 --dry-run --replay "$work/seq" \
  --drone 127.0.0.1 --discovery-port "$port" --log "$work/onboard.log" --no-pin >"$work/out.txt" 2>&1
rc=$?
set -e
cat "$work/out.txt"
[ $rc -eq 0 ] || { echo "dry_run_test: dodge-onboard exited $rc"; exit 1; }
grep -q "dry run, nothing is sent" "$work/out.txt"
grep -q "done (inputs_lost)" "$work/out.txt"   # the replay ran out: hover, then land after 1 s
# The sequence's wall and box are structure: the static map fills during the run and the MPC
# gets its boxes (the status line once a second, the last line at the end).
grep -Eq "t=[0-9]+ s .* map cells [1-9][0-9]*  static boxes [1-9][0-9]*  faces [0-9]+" "$work/out.txt" ||
  { echo "dry_run_test: the static map stayed empty or the MPC got no static boxes"; exit 1; }
grep -Eq "done .* [1-9][0-9]* map cells at the end" "$work/out.txt" ||
  { echo "dry_run_test: the static map was empty at the end"; exit 1; }
"$bin/dodge-log-export" "$work/onboard.log" "$work/export"
[ -f "$work/export/camera.yaml" ] && [ -f "$work/export/poses.csv" ] && [ -f "$work/export/control.csv" ]
n=$(ls "$work/export/depth" | wc -l)
[ "$n" -ge 100 ] || { echo "dry_run_test: only $n frames exported"; exit 1; }
kill -INT $fake; wait $fake || true
grep -q " 0 PCMD" "$work/fake.txt" || { echo "dry_run_test: PCMD reached the drone"; cat "$work/fake.txt"; exit 1; }
echo "dry_run_test: ok ($n frames replayed, logged and exported)"
