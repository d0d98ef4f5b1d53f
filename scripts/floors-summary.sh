#!/usr/bin/env bash
# The table printed at the end of `make floors`:
#   floors-summary.sh FLOORS_DIR NN...
# One row per module (grid size, free %, polygons, table MiB, seconds of its last build, and
# whether this run rebuilt it or it was up to date, or why it failed), then totals and disk use.
set -u
floors=$1
shift
[ $# -gt 0 ] || exit 0
start=$floors/.run-start
printf '\n%-3s %-28s %-11s %7s %9s %10s %8s  %s\n' module name grid 'free %' polygons 'table MiB' seconds status
total_s=0 total_mib=0 ok=0 failed=0 rebuilt=0
for nn in "$@"; do
  d=$floors/$nn
  name=$(sed -n 's/^name //p' "$d/module.params" 2>/dev/null | cut -c1-28)
  secs=0
  for s in grid polygons rays; do
    [ -f "$d/$s.seconds" ] && secs=$(awk -v a="$secs" -v b="$(cat "$d/$s.seconds")" 'BEGIN { print a + b }')
  done
  if ls "$d"/FAILED.* > /dev/null 2>&1; then
    printf '%-6s %-28s %-11s %7s %9s %10s %8s  FAILED %s\n' "$nn" "$name" - - - - - "$(cat "$d"/FAILED.* | head -c 300)"
    failed=$((failed + 1))
    continue
  fi
  if [ ! -f "$d/stats.txt" ]; then
    printf '%-6s %-28s %-11s %7s %9s %10s %8s  not built\n' "$nn" "$name" - - - - -
    failed=$((failed + 1))
    continue
  fi
  # stats.txt: rows cols resolution free% polygons holes triangles table_bytes encoding
  read -r rows cols _res free polys holes _tris bytes enc < "$d/stats.txt"
  mib=$(awk -v b="$bytes" 'BEGIN { printf "%.1f", b / 1048576 }')
  state="up to date"
  for s in grid polygons rays; do
    if [ -f "$d/$s.seconds" ] && [ "$d/$s.seconds" -nt "$start" ]; then state=rebuilt; fi
  done
  [ "$state" = rebuilt ] && rebuilt=$((rebuilt + 1))
  if [ "$polys" -ge 0 ] 2>/dev/null; then pcol="$polys/$holes"; else pcol=-; fi
  printf '%-6s %-28s %-11s %7s %9s %10s %8s  %s (%s)\n' "$nn" "$name" "${rows}x${cols}" "$free" "$pcol" "$mib" "$secs" "$state" "$enc"
  total_s=$(awk -v a="$total_s" -v b="$secs" 'BEGIN { print a + b }')
  total_mib=$(awk -v a="$total_mib" -v b="$mib" 'BEGIN { print a + b }')
  ok=$((ok + 1))
done
disk=$(du -sh "$floors" 2>/dev/null | cut -f1)
printf '%s\n' "---"
printf 'modules: %d ok (%d rebuilt now), %d failed; tables %.1f MiB; build seconds (sum) %.1f; disk used by %s: %s\n' \
  "$ok" "$rebuilt" "$failed" "$total_mib" "$total_s" "$floors" "$disk"
echo "(polygons: eroded free-space polygons/holes; seconds: grid + polygons + rays of the module's last build)"
