#!/usr/bin/env bash
# The peer side by side (issue 14): MRPT's pf-localization (Debian's mrpt-apps) and floorcast on
# the Intel log, the same map (from-log: the scans at the reference poses, 5 cm), 500 particles, a
# start around the first reference pose, on two odometries, one run of each peer on each:
#   log    the log's own odometry (on this corrected log its odometry fields are the reference
#          poses: noise-free);
#   noisy  the same noisy odometry for both: `floorcast noisy-log` writes the synthetic odometry of
#          `floorcast replay --odometry reference` (Table 5.6 with alpha PEER_NOISE, seed PEER_SEED,
#          the "noisy" rows of docs/performance.md) into the scans' odometry fields of a copy of
#          the log; floorcast replays the copy with its odometry (checked here to give the track
#          of --odometry reference on the original), MRPT reads it through carmen2rawlog.
# Prints one table per odometry: both RMSEs after the first 10 % of the scans and both times per
# update.
#   scripts/peer-mrpt.sh [BUILD_DIR] [WORK_DIR]      (make peer)
# Needs: map-tools, raycast-gen and floorcast in BUILD_DIR; carmen2rawlog, ros-map-yaml2mrpt and
# pf-localization (mrpt-apps); the log at $FLOORCAST_DATASETS_DIR (default ../shared/datasets).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "${1:-build}" && pwd)
work=${2:-$build/peer-mrpt}
datasets=${FLOORCAST_DATASETS_DIR:-$here/../../shared/datasets}
noise=${PEER_NOISE:-0.02,0.002,0.01,0.001}
seed=${PEER_SEED:-7}
log=$datasets/logs/intel-corrected.log.gz
floorcast=$build/runtime/app/floorcast
for tool in carmen2rawlog ros-map-yaml2mrpt pf-localization; do
  command -v "$tool" >/dev/null || { echo "peer-mrpt: $tool not found (apt-get install mrpt-apps)" >&2; exit 1; }
done
[ -f "$log" ] || { echo "peer-mrpt: $log not found (set FLOORCAST_DATASETS_DIR)" >&2; exit 1; }
mkdir -p "$work"
work=$(cd "$work" && pwd)

# One map for both: floorcast's from-log grid, read by MRPT through its ROS map importer.
if [ ! -f "$work/rays.h5" ]; then
  "$build/map-tools/map-tools" from-log "$log" --out "$work" --res 5cm >&2
  "$build/raycast-gen/raycast-gen" --grid "$work/grid.h5" --max-range 30m --out "$work/rays.h5" >&2
fi
ros-map-yaml2mrpt -q -w -i "$work/grid.yaml" -d "$work" >&2

# The noisy copy, and the check that floorcast's replay of it is --odometry reference's.
"$floorcast" noisy-log --log "$log" --out "$work/intel-noisy.log" --odometry-noise "$noise" \
  --odometry-seed "$seed" >&2
"$floorcast" replay --rays "$work/rays.h5" --log "$log" --odometry reference --odometry-noise "$noise" \
  --odometry-seed "$seed" --out "$work/noisy-reference.csv" 2>/dev/null

# The start: MRPT's uniform box of +-0.2 m and +-5 degrees around the first reference pose.
read -r x0 y0 th0 < <(zcat "$log" | awk '$1=="FLASER"{n=$2; print $(n+3), $(n+4), $(n+5); exit}')
box() { awk -v v="$1" -v d="$2" 'BEGIN{printf "%.4f", v + d}'; }
yaw=$(awk -v t="$th0" 'BEGIN{printf "%.3f", t * 180 / 3.14159265358979}')

# mrpt NAME LOG MIN_STD_XY MIN_STD_PHI_DEG: pf-localization on LOG (plain CARMEN text) ->
# $work/NAME-mrpt.out. carmen2rawlog writes an observations-only rawlog, for which
# pf-localization builds each step's motion from the odometry increment with MRPT's Gaussian
# model, whose only settings it reads are [DummyOdometryParams] minStdXY and minStdPHI
# (peer-mrpt.ini says why and which values).
mrpt() {
  local name=$1 in=$2
  # MRPT's CARMEN reader spreads FLASER beams by laser_front_laser_resolution (default 0.5 deg):
  # the Intel scans are 1 degree apart. It centres the fan on 0 (-89.5 .. +89.5), half a degree
  # from the log's -90 .. +89, which MRPT's track carries as a heading offset. It takes x y theta
  # as the laser's pose and odom_x odom_y odom_theta as the robot's odometry, and the laser's
  # mount from their difference, scan by scan: on the noisy copy that difference is the noise,
  # so MRPT's copy carries the odometry in both (a zero mount, as on the original log, whose
  # two poses are equal).
  { echo "PARAM laser_front_laser_resolution 1"; echo "PARAM robot_front_laser_max 81.83"
    awk '$1 == "FLASER" { n = $2; $(n + 3) = $(n + 6); $(n + 4) = $(n + 7); $(n + 5) = $(n + 8) } { print }' "$in"
  } >"$work/$name-mrpt.log"
  carmen2rawlog -q -w -i "$work/$name-mrpt.log" -o "$work/$name.rawlog" >&2
  sed -e "s|@MAP@|$work/grid.gridmap.gz|; s|@RAWLOG@|$work/$name.rawlog|; s|@OUT@|$work/$name-mrpt|" \
      -e "s|@INIT_MODE@|1|; s|@MIN_X@|$(box "$x0" -0.2)|; s|@MAX_X@|$(box "$x0" 0.2)|" \
      -e "s|@MIN_Y@|$(box "$y0" -0.2)|; s|@MAX_Y@|$(box "$y0" 0.2)|" \
      -e "s|@MIN_YAW@|$(box "$yaw" -5)|; s|@MAX_YAW@|$(box "$yaw" 5)|" \
      -e "s|@MIN_STD_XY@|$3|; s|@MIN_STD_PHI@|$4|" \
      "$here/peer-mrpt.ini" >"$work/$name-pf.ini"
  rm -rf "$work/$name-mrpt_"*
  pf-localization "$work/$name-pf.ini" >"$work/$name-mrpt.out" 2>&1 </dev/null
}

# MRPT's estimate per step ("PDF estimation: (x,y,phi deg)") as a track with the stamps of
# floorcast's track of the same log (one row per scan each).
mrpt_track() {
  grep "PDF estimation" "$work/$1-mrpt.out" |
    sed 's/.*PDF estimation: (\([^,]*\),\([^,]*\),\([^d]*\)deg).*/\1 \2 \3/' >"$work/$1-mrpt-est.txt"
  awk -F, 'NR > 1 {print $1}' "$work/$1-floorcast.csv" | paste -d' ' - "$work/$1-mrpt-est.txt" |
    awk 'BEGIN {print "t,x,y,theta"} NF == 4 {printf "%s,%s,%s,%.9f\n", $1, $2, $3, $4 * 3.14159265358979 / 180}' \
      >"$work/$1-mrpt.csv"
}

score() {  # eval's lines after the first 10 %
  "$floorcast" eval "$1" --reference "$log" 2>/dev/null |
    awk -F': ' '/after_first_10pct_position/ {p = $2 * 100} /after_first_10pct_heading/ {h = $2} END {printf "%.2f cm  %.2f deg", p, h}'
}
median() { sort -g | awk '{a[NR] = $1} END {printf "%.0f", a[int((NR + 1) / 2)]}'; }
mean() { awk '{s += $1} END {printf "%.0f", s / NR}'; }

# table NAME TITLE: MRPT's and floorcast's rows.
table() {
  # pf-localization writes to logOutput_dir + "_<repetition>_<particles>" (NAME-mrpt_000_0000500).
  # MRPT prints the wall time of each step (exec_times.txt), floorcast the mean wall time of its
  # updates and its thread's CPU time per update: the wall means are the like-for-like figure.
  local times mrpt_median mrpt_mean fc_wall fc_cpu
  times=$(awk 'NR > 1 {print $1 * 1e6}' "$work/$1-mrpt_000_0000500/exec_times.txt")
  mrpt_median=$(echo "$times" | median)
  mrpt_mean=$(echo "$times" | mean)
  fc_wall=$(sed -n 's/.*; \([0-9.]*\) us per update (.*/\1/p' "$work/$1-floorcast.err")
  fc_cpu=$(sed -n 's/.*(\([0-9.]*\) us CPU).*/\1/p' "$work/$1-floorcast.err")
  printf '%-36s %-22s %s\n' "$2" "RMSE after first 10 %" "time per update"
  printf '%-36s %-22s %s us wall mean (median %s)\n' "MRPT pf-localization" \
    "$(score "$work/$1-mrpt.csv")" "$mrpt_mean" "$mrpt_median"
  printf '%-36s %-22s %s us wall mean (%s us CPU)\n' "floorcast replay" \
    "$(score "$work/$1-floorcast.csv")" "$fc_wall" "$fc_cpu"
}

# The log's odometry: noise-free, so MRPT's Gaussian model at its tightest settings.
mrpt log <(zcat "$log") 0.01 0.5
# floorcast, the built-in defaults (no --config), tracking from the first reference pose (0.1 m,
# 3 deg), the same defaults on both odometries.
"$floorcast" replay --rays "$work/rays.h5" --log "$log" --out "$work/log-floorcast.csv" 2>"$work/log-floorcast.err"
mrpt_track log

# The noisy odometry: MRPT's noise floor raised until it held the track (peer-mrpt.ini says how).
mrpt noisy "$work/intel-noisy.log" "${PEER_MRPT_MIN_STD_XY:-0.3}" "${PEER_MRPT_MIN_STD_PHI:-15}"
"$floorcast" replay --rays "$work/rays.h5" --log "$work/intel-noisy.log" --out "$work/noisy-floorcast.csv" \
  2>"$work/noisy-floorcast.err"
if ! cmp -s "$work/noisy-floorcast.csv" "$work/noisy-reference.csv"; then
  echo "peer-mrpt: the replay of $work/intel-noisy.log differs from --odometry reference's ($work/noisy-reference.csv)" >&2
  exit 1
fi
mrpt_track noisy

table log "Intel, 500 particles, log odometry"
echo
table noisy "Intel, 500 particles, noisy odometry"
echo "(noisy: alpha $noise, seed $seed; MRPT minStdXY ${PEER_MRPT_MIN_STD_XY:-0.3} m, minStdPHI ${PEER_MRPT_MIN_STD_PHI:-15} deg)"
