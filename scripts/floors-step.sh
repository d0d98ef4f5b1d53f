#!/usr/bin/env bash
# One step of one module for `make floors` (pipeline/floors.mk):
#   floors-step.sh MODULE_DIR NN STEP [--output FILE] -- COMMAND...
# Runs COMMAND with its output in MODULE_DIR/STEP.log (stdout to FILE instead, atomically, when
# --output is given), records the wall time in MODULE_DIR/STEP.seconds, and on failure names the
# module, the step and the cause (the log's last lines) on stderr and in MODULE_DIR/FAILED.STEP
# (one per step: steps of a module may run in parallel).
set -u
dir=$1 nn=$2 step=$3
shift 3
output=
if [ "${1:-}" = "--output" ]; then output=$2; shift 2; fi
[ "${1:-}" = "--" ] && shift
mkdir -p "$dir"
log=$dir/$step.log
rm -f "$dir/FAILED.$step" "$dir/$step.seconds"
start=$(date +%s%N)
if [ -n "$output" ]; then
  "$@" > "$output.tmp" 2> "$log"
else
  "$@" > "$log" 2>&1
fi
status=$?
end=$(date +%s%N)
seconds=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.2f", (b - a) / 1e9 }')
if [ $status -ne 0 ]; then
  rm -f "${output:+$output.tmp}"
  cause=$(grep -v '^[[:space:]]*$' "$log" | tail -n 3 | tr '\n' ' ' | sed 's/ *$//')
  [ -n "$cause" ] || cause="exit status $status, no output"
  printf '%s: %s\n' "$step" "$cause" > "$dir/FAILED.$step"
  echo "floors: module $nn: $step failed: $cause (log: $log)" >&2
  exit 1
fi
[ -n "$output" ] && mv -f "$output.tmp" "$output"
echo "$seconds" > "$dir/$step.seconds"
[ "$step" = stats ] || echo "floors: module $nn: $step done in ${seconds} s"
