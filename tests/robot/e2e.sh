#!/usr/bin/env bash
# The robot end to end: `floorcast-sim` (the world, the Roomba on a pty, the RPLIDAR through the
# real bridge code to UDP) and `floorcast run` on it, on the lift fixture (tests/robot/fixture:
# module 0 -> door -> module 1 -> lift -> module 2). Every check reads the simulator's truth
# (truth.csv, wheels.csv, events.csv), not the runtime's belief.
#   e2e.sh REPO FLOORCAST FLOORCAST_SIM FLOORS_DIR SCENARIO
# FLOORS_DIR: the fixture's floors, built by the robot.fixture_floors test (e2e.sh ... build).
repo=$1 floorcast=$2 sim=$3 floors=$4 scenario=$5
. "$repo/tests/pipeline/lib.sh"
building=$repo/tests/robot/fixture/building.yaml
K=${E2E_TIME_SCALE:-5}  # robot seconds per real second
port=$((20000 + RANDOM % 20000))

if [ "$scenario" = build ]; then
  make -C "$repo" --no-print-directory -f pipeline/floors.mk -j2 floors-run \
    BUILD="$(dirname "$floors")" FLOORS_DIR="$floors" BUILDING="$building" \
    MAP_TOOLS="$6" RAYCAST_GEN="$7" FLOORS_TOOL="$8"
  exit
fi

sim_pid="" run_pid=""
cleanup() {
  for p in $run_pid $sim_pid; do kill -TERM "$p" 2> /dev/null || true; done
  wait 2> /dev/null || true
  [ -n "${E2E_KEEP:-}" ] && cp -r "$work" "$E2E_KEEP"
  rm -rf "$work"
}
trap cleanup EXIT

# start_sim START [options...]: the world, ready when its ready file appears.
start_sim() {
  local start=$1
  shift
  mkdir -p "$work/sim"
  "$sim" --floors "$floors" --building "$building" --start "$start" --time-scale "$K" \
    --seed 7 --lidar "udp:127.0.0.1:$port" --roomba-link "$work/roomba" --out "$work/sim" \
    --ready "$work/ready" "$@" > "$work/sim.log" 2>&1 &
  sim_pid=$!
  for _ in $(seq 200); do
    [ -s "$work/ready" ] && break
    kill -0 "$sim_pid" 2> /dev/null || { cat "$work/sim.log"; return 1; }
    sleep 0.05
  done
  [ -s "$work/ready" ] || { echo "floorcast-sim wrote no ready file"; cat "$work/sim.log"; return 1; }
  epoch=$(sed -n 's/^epoch_ns=//p' "$work/ready")
  roomba=$(sed -n 's/^roomba=//p' "$work/ready")
}

# start_run [options...]: floorcast run on the simulator's devices.
start_run() {
  "$floorcast" run --floors "$floors" --building "$building" --roomba "$roomba" \
    --lidar "udp://127.0.0.1:$port" --time-scale "$K" --epoch-ns "$epoch" --quiet \
    --state "$work/state.txt" --estimate "$work/estimate.csv" --events "$work/events.csv" \
    --telemetry "$work/telemetry.csv" --record "$work/run.flog" "$@" > "$work/run.log" 2>&1 &
  run_pid=$!
}

# wait_run SECONDS: waits (real time) for floorcast run to exit; its status in $run_status.
wait_run() {
  local limit=$1
  for _ in $(seq $((limit * 10))); do
    kill -0 "$run_pid" 2> /dev/null || break
    sleep 0.1
  done
  local timed_out=0
  if kill -0 "$run_pid" 2> /dev/null; then
    echo "floorcast run did not finish in $limit s"
    kill -TERM "$run_pid"
    timed_out=1
  fi
  run_status=0
  wait "$run_pid" || run_status=$?
  [ "$timed_out" = 0 ] || run_status=124
  run_pid=""
}

stop_sim() {
  kill -TERM "$sim_pid"
  wait "$sim_pid" || true
  sim_pid=""
}

# The simulator's last true pose: "module x y theta".
last_truth() { tail -n 1 "$work/sim/truth.csv" | awk -F, '{ print $2, $3, $4, $5 }'; }
# near MODULE X Y TOL: the last true pose is in MODULE within TOL metres of (X, Y).
near() {
  last_truth | awk -v m="$1" -v x="$2" -v y="$3" -v tol="$4" \
    '{ d = sqrt(($2 - x)^2 + ($3 - y)^2); printf "truth: module %d (%.3f, %.3f), %.3f m from the goal\n", $1, $2, $3, d; exit !($1 == m && d <= tol) }'
}
sim_events() { awk -F, -v k="$1" 'NR > 1 && $2 == k' "$work/sim/events.csv" | wc -l; }
run_events() { awk -F, -v k="$1" 'NR > 1 && $2 == k' "$work/events.csv" | wc -l; }
show_logs() {
  echo "---- floorcast run"
  tail -n 40 "$work/run.log"
  echo "---- floorcast-sim"
  tail -n 20 "$work/sim.log"
}

case $scenario in
  module)  # within one module: the west room, around its pillar
    start_sim 0:0.9,0.8,0
    start_run --start 0:0.9,0.8,0 --goal 0:3.2,2.3 --exit-on-arrival
    wait_run 120
    stop_sim
    check "floorcast run exits 0 on arrival" [ "$run_status" -eq 0 ]
    check "the robot is really at the goal" near 0 3.2 2.3 0.25
    check "no bump with the walls" [ "$(sim_events bump)" -eq 0 ]
    check "arrival announced" [ "$(run_events arrived)" -ge 1 ]
    check "progress announced at 25, 50, 75 %" [ "$(run_events progress)" -ge 3 ]
    ;;
  door)  # across the door into the lift lobby
    start_sim 0:0.9,0.8,0
    start_run --start 0:0.9,0.8,0 --goal 1:3.3,0.9 --exit-on-arrival
    wait_run 180
    stop_sim
    check "floorcast run exits 0 on arrival" [ "$run_status" -eq 0 ]
    check "the simulator saw the robot cross the door" [ "$(sim_events door)" -ge 1 ]
    check "the robot is really at the goal in module 1" near 1 3.3 0.9 0.25
    check "no bump with the walls" [ "$(sim_events bump)" -eq 0 ]
    ;;
  lift)  # door, then the lift to the upper room
    start_sim 0:0.9,0.8,0
    start_run --start 0:0.9,0.8,0 --goal 2:1.0,1.0 --exit-on-arrival
    wait_run 300
    stop_sim
    check "floorcast run exits 0 on arrival" [ "$run_status" -eq 0 ]
    check "the lift carried the robot" [ "$(sim_events lift_arrived)" -eq 1 ]
    check "the robot is really at the goal upstairs" near 2 1.0 1.0 0.25
    check "no bump with the walls" [ "$(sim_events bump)" -eq 0 ]
    ;;
  kidnap)  # carried away mid-route without a word: lost, relocalized globally, arrives anyway
    start_sim 0:0.9,0.8,0 --kidnap 9:0:3.0,2.4,3.14159
    start_run --start 0:0.9,0.8,0 --goal 1:3.3,0.9 --exit-on-arrival
    wait_run 300
    stop_sim
    check "floorcast run exits 0 on arrival" [ "$run_status" -eq 0 ]
    check "the kidnap happened" [ "$(sim_events kidnap)" -eq 1 ]
    check "the runtime noticed it was lost" [ "$(run_events lost)" -ge 1 ]
    check "and relocalized" [ "$(run_events relocalized)" -ge 1 ]
    check "the robot is really at the goal" near 1 3.3 0.9 0.25
    ;;
  lidar-silent)  # the LIDAR goes quiet for 4 s mid-route: the robot stops, then resumes
    start_sim 0:0.9,0.8,0 --lidar-silent 10:4
    start_run --start 0:0.9,0.8,0 --goal 1:3.3,0.9 --exit-on-arrival
    wait_run 240
    stop_sim
    check "floorcast run exits 0 on arrival" [ "$run_status" -eq 0 ]
    check "the LIDAR was silenced" [ "$(sim_events lidar_silent)" -eq 1 ]
    check "the runtime said so" [ "$(run_events no_scan)" -ge 1 ]
    # From 1.3 s after the silence (the stale-scan timeout, 0.6 s, a cycle, and the base's
    # braking from 0.35 m/s at about 1 m/s^2; 1.0 s left 50 ms on a loaded machine) to its end,
    # the wheels stand still; wheels.csv has a row per change, so the speed at 11.3 s is the
    # last row before it.
    check "the wheels stood still while the LIDAR was silent" awk -F, '
      NR > 1 {
        if ($1 > 11.3 && !seen) { seen = 1; if (l != 0 || r != 0) bad = 1 }
        if ($1 >= 11.3 && $1 <= 13.9 && ($2 != 0 || $3 != 0)) bad = 1
        l = $2; r = $3
      }
      END { if (!seen && (l != 0 || r != 0)) bad = 1; exit bad }' "$work/sim/wheels.csv"
    check "the robot is really at the goal" near 1 3.3 0.9 0.25
    ;;
  port-drop)  # the Roomba's serial port vanishes for 2 s and comes back
    start_sim 0:0.9,0.8,0 --roomba-drop 10:2
    start_run --start 0:0.9,0.8,0 --goal 1:3.3,0.9 --exit-on-arrival
    wait_run 240
    stop_sim
    check "floorcast run exits 0 on arrival" [ "$run_status" -eq 0 ]
    check "the port was dropped and came back" [ "$(sim_events roomba_back)" -eq 1 ]
    check "the runtime reported the Roomba link" [ "$(run_events roomba)" -ge 1 ]
    check "the robot is really at the goal" near 1 3.3 0.9 0.25
    ;;
  sigterm)  # SIGTERM mid-route: motors stopped within 100 ms, pose saved, --resume continues
    start_sim 0:0.9,0.8,0
    start_run --start 0:0.9,0.8,0 --goal 1:3.3,0.9
    # The simulator's clock (steady_clock = CLOCK_MONOTONIC, its epoch and scale from the ready
    # file); truth.csv appears only when the simulator exits, so the checks come at the end.
    sim_now() { python3 -c "import time; print((time.monotonic_ns() - $epoch) * $K / 1e9)"; }
    until awk -v t="$(sim_now)" 'BEGIN { exit !(t >= 12) }'; do sleep 0.1; done
    t_kill=$(sim_now)
    kill -TERM "$run_pid"
    wait_run 10
    check "floorcast run exits 0 on SIGTERM" [ "$run_status" -eq 0 ]
    check "the pose was saved" test -s "$work/state.txt"
    start_run --resume --goal 1:3.3,0.9 --exit-on-arrival
    wait_run 180
    resume_status=$run_status
    stop_sim
    check "the robot had driven a metre before the signal (truth)" awk -F, -v t="$t_kill" \
      'NR > 2 && $1 <= t && $2 == m { d += sqrt(($3 - x)^2 + ($4 - y)^2) } NR > 1 { m = $2; x = $3; y = $4 } END { exit !(d > 1.0) }' \
      "$work/sim/truth.csv"
    # The first zero-speed row after the signal, in robot seconds: 100 ms real = 0.1 K.
    t_stop=$(awk -F, -v t="$t_kill" 'NR > 1 && $1 >= t && $2 == 0 && $3 == 0 { print $1; exit }' "$work/sim/wheels.csv")
    check "the motors stopped within 100 ms of SIGTERM (sim t $t_kill -> ${t_stop:-never})" \
      awk -v a="$t_kill" -v b="${t_stop:-1e9}" -v k="$K" 'BEGIN { exit !(b - a <= 0.1 * k) }'
    check "--resume continues to the goal" [ "$resume_status" -eq 0 ]
    check "the robot is really at the goal" near 1 3.3 0.9 0.25
    ;;
  *)
    echo "unknown scenario $scenario"
    exit 2
    ;;
esac
[ "$fails" -eq 0 ] || show_logs
finish
