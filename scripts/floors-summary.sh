#!/usr/bin/env bash
# The table printed at the end of `make floors`:
#   floors-summary.sh FLOORS_DIR NN...
# One row per module (grid size, free %, polygons, table MiB, seconds of its last build, and
# whether this run rebuilt it or it was up to date, or why it failed), then totals and disk use.
# Bash builtins gather the figures and one awk formats them: a no-op `make floors` is mostly this.
set -u
floors=$1
shift
[ $# -gt 0 ] || exit 0
start=$floors/.run-start
rows=
for nn in "$@"; do
  d=$floors/$nn
  name=
  if [ -f "$d/module.params" ]; then
    while read -r key value; do
      if [ "$key" = name ]; then name=$value; break; fi
    done < "$d/module.params"
  fi
  secs=
  state="up to date"
  for s in grid polygons rays; do
    if [ -f "$d/$s.seconds" ]; then
      read -r t < "$d/$s.seconds"
      secs="$secs $t"
      [ "$d/$s.seconds" -nt "$start" ] && state=rebuilt
    fi
  done
  failed=
  for f in "$d"/FAILED.*; do
    [ -f "$f" ] || continue
    read -r line < "$f"
    failed="$failed$line "
  done
  stats=-
  if [ -z "$failed" ] && [ -f "$d/stats.txt" ]; then
    read -r stats < "$d/stats.txt"
  elif [ -z "$failed" ]; then
    failed="not built"
  fi
  # Tab-separated: nn, name, stats (rows cols res free% polygons holes triangles bytes enc),
  # seconds, state, failure.
  rows+="$nn"$'\t'"$name"$'\t'"$stats"$'\t'"$secs"$'\t'"$state"$'\t'"$failed"$'\n'
done
disk=$(du -sh "$floors" 2> /dev/null)
printf '%s' "$rows" | awk -F'\t' -v disk="${disk%%[[:space:]]*}" -v floors="$floors" '
BEGIN {
  printf "\n%-6s %-28s %-11s %7s %9s %10s %8s  %s\n", "module", "name", "grid", "free %", "polygons", "table MiB", "seconds", "status"
}
{
  secs = 0; n = split($4, t, " "); for (i = 1; i <= n; i++) secs += t[i]
  name = substr($2, 1, 28)
  if ($6 != "") {
    printf "%-6s %-28s %-11s %7s %9s %10s %8s  FAILED %s\n", $1, name, "-", "-", "-", "-", "-", substr($6, 1, 300)
    failed++; next
  }
  split($3, s, " ")
  mib = s[8] / 1048576
  polys = (s[5] >= 0) ? s[5] "/" s[6] : "-"
  printf "%-6s %-28s %-11s %7s %9s %10.1f %8.1f  %s (%s)\n", $1, name, s[1] "x" s[2], s[4], polys, mib, secs, $5, s[9]
  ok++; total_mib += mib; total_s += secs; if ($5 == "rebuilt") rebuilt++
}
END {
  print "---"
  printf "modules: %d ok (%d rebuilt now), %d failed; tables %.1f MiB; build seconds (sum) %.1f; disk used by %s: %s\n", ok, rebuilt, failed, total_mib, total_s, floors, disk
  print "(polygons: eroded free-space polygons/holes; seconds: grid + polygons + rays of the module'"'"'s last build)"
}'
