#!/usr/bin/env bash
# `make demo`: the robot drives the campus from module 0 to module 14 (doors 0-1-2, the lift
# 2-7-12, doors 12-13-14) in the world simulator with people walking, and the run is scored
# against the simulator's truth. docs/running.md "make demo".
#   scripts/demo.sh BUILD_DIR   (env: KIDNAP=1, KIDNAP_AT=T:MODULE:x,y,theta, TIME_SCALE=K,
#                                PEOPLE=N, DEMO_OUT=DIR)
set -euo pipefail
build=${1:-build}
out=${DEMO_OUT:-$build/demo}
floors=$build/floors
building=data/building.yaml
K=${TIME_SCALE:-4}
[ -n "$K" ] || K=4
people=${PEOPLE:-4}
[ -n "$people" ] || people=4
floorcast=$build/runtime/app/floorcast
sim=$build/sim/world/floorcast-sim
start=0:20.0,10.0,0
goal=14:17.5,10.0
port=$((20000 + RANDOM % 20000))
for b in "$floorcast" "$sim"; do
  [ -x "$b" ] || { echo "demo: $b is missing (make build)" >&2; exit 1; }
done

rm -rf "$out.tmp"
mkdir -p "$out.tmp/sim"
sim_args=()
if [ -n "${KIDNAP_AT:-}" ]; then
  # Another kidnap (robot seconds, module, pose in its frame: metres, radians).
  KIDNAP=1
  sim_args+=(--kidnap "$KIDNAP_AT")
elif [ "${KIDNAP:-0}" = 1 ]; then
  # Carried about 17 m back along module 1's corridor of identical offices without a word,
  # 150 s (robot time) into the run.
  sim_args+=(--kidnap "150:1:12.0,10.0,0")
fi

sim_pid="" run_pid=""
cleanup() {
  for p in $run_pid $sim_pid; do kill -TERM "$p" 2> /dev/null || true; done
  wait 2> /dev/null || true
}
trap cleanup EXIT

echo "demo: module 0 -> module 14, time scale $K, $people people$([ "${KIDNAP:-0}" = 1 ] && echo ", a kidnap")"
"$sim" --floors "$floors" --building "$building" --start "$start" --time-scale "$K" \
  --people "$people" --lidar "udp:127.0.0.1:$port" --out "$out.tmp/sim" \
  --ready "$out.tmp/ready" "${sim_args[@]}" > "$out.tmp/sim.log" 2>&1 &
sim_pid=$!
for _ in $(seq 600); do
  [ -s "$out.tmp/ready" ] && break
  kill -0 "$sim_pid" 2> /dev/null || { cat "$out.tmp/sim.log" >&2; exit 1; }
  sleep 0.05
done
[ -s "$out.tmp/ready" ] || { echo "demo: floorcast-sim did not start" >&2; exit 1; }
epoch=$(sed -n 's/^epoch_ns=//p' "$out.tmp/ready")
roomba=$(sed -n 's/^roomba=//p' "$out.tmp/ready")

http_port=$((port + 1))
"$floorcast" run --floors "$floors" --building "$building" --roomba "$roomba" \
  --lidar "udp://127.0.0.1:$port" --start "$start" --goal "$goal" --time-scale "$K" \
  --http "127.0.0.1:$http_port" \
  --epoch-ns "$epoch" --quiet --exit-on-arrival --state "$out.tmp/state.txt" \
  --estimate "$out.tmp/estimate.csv" --events "$out.tmp/events.csv" \
  --telemetry "$out.tmp/telemetry.csv" --record "$out.tmp/run.flog" \
  2>&1 | tee "$out.tmp/run.log" &
run_pid=$!
# The operator at the console: when the robot gives up relocalizing and asks for its pose
# (docs/running.md "Lost"; a kidnap into module 1's corridor of identical offices), they look at
# the robot and click where it is: here the simulator's true pose, from its truth file as flushed
# so far. Each answer is printed and counted in operator.txt.
operator_answers=0
answer_operator() {
  command -v curl > /dev/null || return 0
  local status truth row t m x y th
  status=$(curl -s --max-time 2 "http://127.0.0.1:$http_port/api/status") || return 0
  case $status in *"set the pose"*) ;; *) return 0 ;; esac
  truth=$(ls "$out.tmp/sim"/truth.csv.tmp.* 2> /dev/null | head -n 1)
  [ -n "$truth" ] || return 0
  row=$(tail -n 1 "$truth")
  IFS=, read -r t m x y th <<< "$row"
  curl -s --max-time 2 -X POST -H 'Content-Type: application/json' \
    -d "{\"kind\":\"set_start\",\"module\":$m,\"x\":$x,\"y\":$y,\"theta\":$th}" \
    "http://127.0.0.1:$http_port/api/request" > /dev/null || return 0
  operator_answers=$((operator_answers + 1))
  echo "demo: the robot asked for its pose at t = $t s; the operator set module $m ($x, $y, $th rad)"
  sleep 3
}
# The whole route is ~10 minutes of robot time; give up after 10 minutes of real time.
limit=$((SECONDS + 600))
while kill -0 "$run_pid" 2> /dev/null && [ $SECONDS -lt $limit ]; do
  sleep 1
  answer_operator
done
echo "$operator_answers" > "$out.tmp/operator.txt"
if kill -0 "$run_pid" 2> /dev/null; then
  echo "demo: not arrived after 10 minutes; stopping" >&2
  kill -TERM "$run_pid" || true
fi
wait "$run_pid" || true
run_pid=""
kill -TERM "$sim_pid"
wait "$sim_pid" || true
sim_pid=""

cp "$out.tmp/sim/truth.csv" "$out.tmp/truth.csv"
"$floorcast" telemetry "$out.tmp/telemetry.csv" --png "$out.tmp/cycle.png" > "$out.tmp/telemetry.txt"
"$floorcast" score --truth "$out.tmp/truth.csv" --estimate "$out.tmp/estimate.csv" \
  --telemetry "$out.tmp/telemetry.csv" --events "$out.tmp/events.csv" \
  --sim-events "$out.tmp/sim/events.csv" --floors "$floors" --building "$building" \
  --out "$out.tmp"
echo "operator answers $operator_answers (the robot asked for its pose; operator.txt)"
rm -rf "$out"
mv "$out.tmp" "$out"
echo "demo: written to $out (summary.json, truth.csv, estimate.csv, traj-NN.png, cycle.png, run.flog)"
