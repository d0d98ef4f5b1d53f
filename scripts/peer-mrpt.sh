#!/usr/bin/env bash
# The peer side by side (issue 14): MRPT's pf-localization (Debian's mrpt-apps) and floorcast on
# the Intel log, the same map (from-log: the scans at the reference poses, 5 cm), the same
# odometry (the log's own), 500 particles, a start around the first reference pose; prints both
# RMSEs after the first 10 % of the scans and both times per update, from one run of each.
#   scripts/peer-mrpt.sh [BUILD_DIR] [WORK_DIR]      (make peer)
# Needs: map-tools, raycast-gen and floorcast in BUILD_DIR; carmen2rawlog, ros-map-yaml2mrpt and
# pf-localization (mrpt-apps); the log at $FLOORCAST_DATASETS_DIR (default ../shared/datasets).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "${1:-build}" && pwd)
work=${2:-$build/peer-mrpt}
datasets=${FLOORCAST_DATASETS_DIR:-$here/../../shared/datasets}
log=$datasets/logs/intel-corrected.log.gz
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

# MRPT's CARMEN reader spreads FLASER beams by laser_front_laser_resolution (default 0.5 deg):
# the Intel scans are 1 degree apart. It centres the fan on 0 (-89.5 .. +89.5), half a degree
# from the log's -90 .. +89, which MRPT's track carries as a heading offset.
{ echo "PARAM laser_front_laser_resolution 1"; echo "PARAM robot_front_laser_max 81.83"; zcat "$log"; } >"$work/intel.log"
carmen2rawlog -q -w -i "$work/intel.log" -o "$work/intel.rawlog" >&2

# The start: MRPT's uniform box of +-0.2 m and +-5 degrees around the first reference pose.
read -r x0 y0 th0 < <(zcat "$log" | awk '$1=="FLASER"{n=$2; print $(n+3), $(n+4), $(n+5); exit}')
box() { awk -v v="$1" -v d="$2" 'BEGIN{printf "%.4f", v + d}'; }
yaw=$(awk -v t="$th0" 'BEGIN{printf "%.3f", t * 180 / 3.14159265358979}')
sed -e "s|@MAP@|$work/grid.gridmap.gz|; s|@RAWLOG@|$work/intel.rawlog|; s|@OUT@|$work/mrpt|" \
    -e "s|@INIT_MODE@|1|; s|@MIN_X@|$(box "$x0" -0.2)|; s|@MAX_X@|$(box "$x0" 0.2)|" \
    -e "s|@MIN_Y@|$(box "$y0" -0.2)|; s|@MAX_Y@|$(box "$y0" 0.2)|" \
    -e "s|@MIN_YAW@|$(box "$yaw" -5)|; s|@MAX_YAW@|$(box "$yaw" 5)|" \
    "$here/peer-mrpt.ini" >"$work/pf.ini"
rm -rf "$work"/mrpt*
pf-localization "$work/pf.ini" >"$work/mrpt.out" 2>&1 </dev/null

# floorcast, the built-in defaults, tracking from the first reference pose (0.1 m, 3 deg).
"$build/runtime/app/floorcast" replay --rays "$work/rays.h5" --log "$log" --out "$work/floorcast.csv" 2>"$work/floorcast.err"

# MRPT's estimate per step ("PDF estimation: (x,y,phi deg)") as a track with the scans' stamps.
grep "PDF estimation" "$work/mrpt.out" | sed 's/.*PDF estimation: (\([^,]*\),\([^,]*\),\([^d]*\)deg).*/\1 \2 \3/' >"$work/mrpt-est.txt"
awk -F, 'NR > 1 {print $1}' "$work/floorcast.csv" | paste -d' ' - "$work/mrpt-est.txt" |
  awk 'BEGIN {print "t,x,y,theta"} NF == 4 {printf "%s,%s,%s,%.9f\n", $1, $2, $3, $4 * 3.14159265358979 / 180}' >"$work/mrpt.csv"

score() {  # eval's lines after the first 10 %
  "$build/runtime/app/floorcast" eval "$1" --reference "$log" 2>/dev/null |
    awk -F': ' '/after_first_10pct_position/ {p = $2 * 100} /after_first_10pct_heading/ {h = $2} END {printf "%.2f cm  %.2f deg", p, h}'
}
# pf-localization writes to logOutput_dir + "_<repetition>_<particles>" (mrpt_000_0000500).
mrpt_us=$(find "$work" -path "*/mrpt_*" -name exec_times.txt -exec awk 'NR > 1 {print $1 * 1e6}' {} \;)
median() { sort -g | awk '{a[NR] = $1} END {printf "%.0f", a[int((NR + 1) / 2)]}'; }
fc_us=$(sed -n 's/.*(\([0-9.]*\) us CPU).*/\1/p' "$work/floorcast.err")
printf '%-24s %-22s %s\n' "Intel, 500 particles" "RMSE after first 10 %" "time per update"
printf '%-24s %-22s %s us (median wall)\n' "MRPT pf-localization" "$(score "$work/mrpt.csv")" "$(echo "$mrpt_us" | median)"
printf '%-24s %-22s %s us (mean CPU)\n' "floorcast replay" "$(score "$work/floorcast.csv")" "$fc_us"
