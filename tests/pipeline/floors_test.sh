#!/usr/bin/env bash
# The logic of `make floors` (pipeline/floors.mk) on the two-module fixture, with a stand-in for
# map-tools and raycast-gen that logs its calls: first build, no-op, incremental rebuild after
# touching one input / editing one module's entry / changing a ray option / rebuilding a tool,
# MODULES subsets, a failing module that leaves the other built, and the summary table.
#   floors_test.sh REPO FLOORS_TOOL FAKE_TOOL
repo=$1 floors_tool=$2 fake_src=$3
. "$repo/tests/pipeline/lib.sh"

cp -r "$repo/tests/pipeline/fixture" "$work/b"
cp "$fake_src" "$work/fake-tool"  # a copy we may touch, as if the tool were rebuilt
export FLOORCAST_FAKE_LOG=$work/calls.log
floors=$work/floors
run() {  # run [make args...]: output in $work/out, status in $status
  : > "$FLOORCAST_FAKE_LOG"
  status=0
  make -C "$repo" --no-print-directory -f pipeline/floors.mk -j2 floors-run BUILD="$work/build" \
    FLOORS_DIR="$floors" BUILDING="$work/b/building.yaml" MAP_TOOLS="$work/fake-tool" \
    RAYCAST_GEN="$work/fake-tool" FLOORS_TOOL="$floors_tool" "$@" > "$work/out" 2>&1 || status=$?
}
calls() { wc -l < "$FLOORCAST_FAKE_LOG"; }

run
check "first build succeeds" [ "$status" -eq 0 ]
check "first build runs 3 steps per module" [ "$(calls)" -eq 6 ]
check "every artifact exists" test -f "$floors/00/grid.h5" -a -f "$floors/00/navmesh.h5" -a -f "$floors/00/rays.h5" -a -f "$floors/01/rays.h5"
check "summary lists module 00 rebuilt" grep -qE '^00 +West room +8x10 +[0-9.]+ +1/0 .* rebuilt \(uint16\)' "$work/out"
check "summary lists module 01 rebuilt" grep -qE '^01 +East room .* rebuilt' "$work/out"
check "summary totals" contains "$work/out" "modules: 2 ok (2 rebuilt now), 0 failed"

# (The no-op's time is a performance figure, measured in docs/performance.md, not tested here.)
run
check "no-op runs no tool" [ "$(calls)" -eq 0 ]
check "no-op reports both up to date" [ "$(count_lines "$work/out" "up to date (uint16)")" -eq 2 ]

touch "$work/b/modules/01/plan.png"
run
check "touching module 1's print rebuilds module 1 only" [ "$(sort "$FLOORCAST_FAKE_LOG" | tr '\n' ' ')" = "grid 1 polygons 1 rays $floors/01/grid.h5 " ]
check "... and the summary says so" grep -qE '^00 .*up to date' "$work/out"

touch "$work/b/modules/00/walls.csv"
run
check "touching module 0's walls reruns its polygons only" [ "$(cat "$FLOORCAST_FAKE_LOG")" = "polygons 0" ]

sed -i 's/seeds: \[\[2.21, 0.81\]\]/seeds: [[2.3, 0.9]]/' "$work/b/building.yaml"
run
check "editing module 1's entry rebuilds module 1 only" [ "$(sort "$FLOORCAST_FAKE_LOG" | tr '\n' ' ')" = "grid 1 polygons 1 rays $floors/01/grid.h5 " ]

sed -i 's/^# The building manifest/# A comment changed. The building manifest/' "$work/b/building.yaml"
run
check "a comment-only edit of building.yaml rebuilds nothing" [ "$(calls)" -eq 0 ]

run RAYS_ENCODING=uint8
check "a ray option change recasts every table and nothing else" [ "$(sort "$FLOORCAST_FAKE_LOG" | cut -d' ' -f1 | tr '\n' ' ')" = "rays rays " ]
check "the summary shows the uint8 encoding" [ "$(count_lines "$work/out" "rebuilt (uint8)")" -eq 2 ]
run RAYS_ENCODING=uint8
check "... and is stable" [ "$(calls)" -eq 0 ]

touch "$work/fake-tool"
run RAYS_ENCODING=uint8
check "a tool relinked into the same bytes rebuilds nothing" [ "$(calls)" -eq 0 ]
printf '\0' >> "$work/fake-tool"
run RAYS_ENCODING=uint8
check "a changed tool rebuilds every module" [ "$(calls)" -eq 6 ]

touch "$work/b/modules/00/plan.png" "$work/b/modules/01/plan.png"
run RAYS_ENCODING=uint8 MODULES="1"
check "MODULES=1 builds module 1 only" [ "$(sort "$FLOORCAST_FAKE_LOG" | tr '\n' ' ')" = "grid 1 polygons 1 rays $floors/01/grid.h5 " ]
check "MODULES=1 summarises module 1 only" lacks "$work/out" "West room"
run RAYS_ENCODING=uint8 MODULES="00 01"
check "MODULES=\"00 01\" then builds the rest" [ "$(sort "$FLOORCAST_FAKE_LOG" | tr '\n' ' ')" = "grid 0 polygons 0 rays $floors/00/grid.h5 " ]
run MODULES="7"
check "an unknown module is refused" [ "$status" -ne 0 ]
check "... naming it" contains "$work/out" "module '7' is not in"

# A failing module: module 1's print is corrupt; module 0 still builds and the run fails.
cp "$floors/01/rays.h5" "$work/rays-01-before"
printf 'not a png' > "$work/b/modules/01/plan.png"
touch "$work/b/modules/00/plan.png"
run RAYS_ENCODING=uint8
check "a failing module fails the run" [ "$status" -ne 0 ]
check "the failure names the module, the step and the cause" contains "$work/out" "floors: module 01: grid failed: fake-tool: $work/b/modules/01/plan.png: not a PNG image"
check "the other module is still built" [ "$(sort "$FLOORCAST_FAKE_LOG" | tr '\n' ' ')" = "grid 0 polygons 0 rays $floors/00/grid.h5 " ]
check "the summary marks the failed module" grep -qE '^01 +East room .*FAILED grid: fake-tool: .*not a PNG image' "$work/out"
check "the summary still shows module 0" grep -qE '^00 +West room .*rebuilt' "$work/out"
check "the failed module's previous table is left as it was" cmp -s "$floors/01/rays.h5" "$work/rays-01-before"
run RAYS_ENCODING=uint8
check "a failed module is retried on the next run, and fails again while its print is corrupt" \
  [ "$status" -ne 0 ]
check "... naming it again" contains "$work/out" "floors: module 01: grid failed"
check "... while module 0 stays up to date" [ "$(calls)" -eq 0 ]
cp "$repo/tests/pipeline/fixture/modules/01/plan.png" "$work/b/modules/01/plan.png"
run RAYS_ENCODING=uint8
check "after the fix the run succeeds" [ "$status" -eq 0 ]
check "... rebuilding module 1 only" [ "$(sort "$FLOORCAST_FAKE_LOG" | tr '\n' ' ')" = "grid 1 polygons 1 rays $floors/01/grid.h5 " ]
check "... and the failure mark is gone" test ! -e "$floors/01/FAILED.grid"

# A manifest error stops before any module, with the parser's message.
sed -i 's/^format_version: 1/format_version: 1\nflor: 2/' "$work/b/building.yaml"
run
check "a bad building.yaml fails the run" [ "$status" -ne 0 ]
check "... with the parser's message naming the key" contains "$work/out" "'flor': unknown key"
check "... and no stale summary" lacks "$work/out" "up to date"

cat "$work/out"
finish
