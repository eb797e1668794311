#!/usr/bin/env bash
# dodge-onboard --dry-run with the static map on a sequence of the `partition` scenario: the
# camera flies straight at the partition, and the commands computed along it must not drive
# the MAV into it (check_commands_clear); with the map off the same check must fail.
#   dry_run_partition_test.sh BIN_DIR DODGE_SIM SCENARIO_DIR WORK_DIR
# The sequence is rendered here by dodge-sim (a recording of the scenario's 848 x 480 frames is
# 0.5 MB a frame, too large to commit): harness/scenarios/partition.yaml cut to its first 2.7 s
# at 212 x 120 pixels, flown with the map off, so that the MAV heads at the partition and ends
# with its centre 0.9 m from it instead of turning away (a flight that avoids it would leave nothing to
# check: its commands are never near the partition). dodge-onboard replays its poses whatever
# it commands; each command is judged from the state it was computed for.
set -euo pipefail
bin=$1 sim=$2 scenarios=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
# The partition of partition.yaml: centre (4, 0, 1.2), size 0.2 x 3.0 x 2.4.
partition=3.9,-1.5,0.0,4.1,1.5,2.4
sed 's/^duration_s: .*/duration_s: 2.7/' "$scenarios/partition.yaml" >"$work/scenario.yaml"
echo "sensor: {width: 212, height: 120, fx: 107.5, fy: 107.5}" >>"$work/scenario.yaml"
printf 'map:\n  enabled: false\n' >"$work/blind.yaml"
"$sim" --scenario "$work/scenario.yaml" --seed 1 --runs 1 --save-frames --no-report \
  --params "$work/blind.yaml" --out "$work/sim" >"$work/sim.txt" 2>&1 ||
  { cat "$work/sim.txt"; echo "dry_run_partition_test: dodge-sim failed"; exit 1; }
seq="$work/sim/run-1/frames"

# dry_run NAME MAP_ENABLED: dodge-onboard against its own fake drone, the log exported to
# NAME/export; prints dodge-onboard's output.
dry_run() {
  local dir="$work/$1"
  mkdir -p "$dir"
  "$bin/dodge-fake-bebop" --address 127.0.0.1 --discovery-port 0 --duration 30 >"$dir/fake.txt" &
  local fake=$!
  for _ in $(seq 100); do grep -q "discovery on" "$dir/fake.txt" && break; sleep 0.05; done
  local port
  port=$(sed -n 's/.*discovery on 127.0.0.1:\([0-9]*\),.*/\1/p' "$dir/fake.txt")
  [ -n "$port" ] || { kill $fake; echo "dry_run_partition_test: the fake drone did not start"; exit 1; }
  printf 'onboard:\n  link_bind: 127.0.0.1\n  d2c_port: 0\n  pose_bind: 127.0.0.1\n  pose_port: 0\n' >"$dir/params.yaml"
  printf 'map:\n  enabled: %s\n' "$2" >>"$dir/params.yaml"
  local rc=0
  "$bin/dodge-onboard" --params "$dir/params.yaml" --goal 8,0,1.2 --dry-run --replay "$seq" \
    --drone 127.0.0.1 --discovery-port "$port" --log "$dir/onboard.log" --no-pin >"$dir/out.txt" 2>&1 || rc=$?
  kill -INT $fake; wait $fake || true
  cat "$dir/out.txt"
  [ $rc -eq 0 ] || { echo "dry_run_partition_test: dodge-onboard ($1) exited $rc"; exit 1; }
  grep -q " 0 PCMD" "$dir/fake.txt" || { echo "dry_run_partition_test: PCMD reached the drone"; exit 1; }
  "$bin/dodge-log-export" "$dir/onboard.log" "$dir/export" >/dev/null
}

dry_run map true
out="$work/map/out.txt"
grep -Eq "t=[0-9]+ s .* map cells [1-9][0-9]*  static boxes [1-9][0-9]*  faces [1-9][0-9]*" "$out" ||
  { echo "dry_run_partition_test: the map stayed empty or the MPC got no faces"; exit 1; }
grep -Eq "done .* [1-9][0-9]* map cells at the end" "$out" ||
  { echo "dry_run_partition_test: the map was empty at the end"; exit 1; }
"$bin/check_commands_clear" "$work/map/export/control.csv" --box "$partition" ||
  { echo "dry_run_partition_test: with the map a command drove into the partition"; exit 1; }

# Without the map the planner does not see the partition (it is structure): the check must
# find commands that drive into it, or it could not have failed above.
dry_run blind false
if "$bin/check_commands_clear" "$work/blind/export/control.csv" --box "$partition"; then
  echo "dry_run_partition_test: without the map no command drove into the partition: the check sees nothing"
  exit 1
fi
echo "dry_run_partition_test: ok"
