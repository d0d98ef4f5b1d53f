#!/usr/bin/env bash
# `make floors` with the real map-tools and raycast-gen on the two-room fixture
# (tests/pipeline/fixture, written by campus-gen --layout tiny): every artifact built and valid,
# the summary's figures, the crop origin exact, a corrupt print failing its module alone, and
# the bundle -> deploy -> verify round trip on real artifacts.
#   floors_e2e_test.sh REPO FLOORS_TOOL MAP_TOOLS RAYCAST_GEN
repo=$1 floors_tool=$2 map_tools=$3 raycast=$4
. "$repo/tests/pipeline/lib.sh"

cp -r "$repo/tests/pipeline/fixture" "$work/b"
floors=$work/floors
run() {
  status=0
  make -C "$repo" --no-print-directory -f pipeline/floors.mk -j2 floors-run BUILD="$work/build" \
    FLOORS_DIR="$floors" BUILDING="$work/b/building.yaml" MAP_TOOLS="$map_tools" \
    RAYCAST_GEN="$raycast" FLOORS_TOOL="$floors_tool" "$@" > "$work/out" 2>&1 || status=$?
}

run
cat "$work/out"
check "make floors succeeds on the fixture" [ "$status" -eq 0 ]
for nn in 00 01; do
  for f in grid.h5 grid.pgm grid.yaml preview.png navmesh.h5 navmesh.png rays.h5; do
    check "module $nn has $f" test -s "$floors/$nn/$f"
  done
  check "module $nn's artifacts validate (map-tools info)" bash -c "'$map_tools' info '$floors/$nn/rays.h5' > /dev/null && '$map_tools' info '$floors/$nn/navmesh.h5' > /dev/null"
done
# The 4.02 m x 3.02 m drawing (outline + half strokes) at 5 cm: 81 x 61 cells; the east room 61 x 61.
check "module 00's grid is the drawing cropped exactly (61x81)" grep -qE '^00 +West room +61x81 ' "$work/out"
check "module 01's grid is 61x61" grep -qE '^01 +East room +61x61 ' "$work/out"
check "the crop starts at the margin (20 px)" grep -q "crop 402x302 at 20,20" "$floors/00/grid.log"
check "every stray mark was removed as a speck" grep -q "4 specks removed" "$floors/00/grid.log"
check "the portal reached the navmesh" grep -q "1 portals" "$floors/00/polygons.log"
free0=$(awk '{print $4}' "$floors/00/stats.txt")
check "module 00 is mostly free (${free0} %)" awk -v f="$free0" 'BEGIN { exit !(f > 55 && f < 75) }'
# Compact by default (RAYS_LAYOUT): tiles, zstd, well under the dense 61 x 81 x 360 uint16 bytes.
check "the table is compact (> 0, < 61 x 81 x 360 uint16 = 3.5 MB)" awk -v b="$(awk '{print $8}' "$floors/00/stats.txt")" 'BEGIN { exit !(b > 0 && b < 61 * 81 * 360 * 2) }'
check "the table's layout is compact" grep -q "^layout compact" "$floors/rays.params"
agree=$(sed -n 's/.*IoU \([0-9.]*\).*/\1/p' "$floors/00/polygons.log")
check "print and polygons agree (IoU ${agree} >= 0.9)" awk -v a="$agree" 'BEGIN { exit !(a >= 0.9) }'

run RAYS_ENCODING=uint8
check "the compact table rebuilds" [ "$status" -eq 0 ]
check "... as uint8, half the size" [ "$(awk '{print $8}' "$floors/00/stats.txt")" -lt $((61 * 81 * 360 * 2)) ]
check "... and the summary says uint8" grep -qE '^00 .*rebuilt \(uint8\)' "$work/out"

head -c 100 "$repo/tests/pipeline/fixture/modules/01/plan.png" > "$work/b/modules/01/plan.png"
touch "$work/b/modules/00/plan.png"
run RAYS_ENCODING=uint8
check "a truncated print fails the run" [ "$status" -ne 0 ]
check "... naming module 01 and the grid step" contains "$work/out" "floors: module 01: grid failed: "
check "... and the cause" contains "$work/out" "modules/01/plan.png: cannot decode the PNG image"
check "... while module 00 rebuilds" grep -qE '^00 +West room .*rebuilt' "$work/out"
check "... and the summary marks 01" grep -qE '^01 +East room .*FAILED grid: .*cannot decode the PNG' "$work/out"
cp "$repo/tests/pipeline/fixture/modules/01/plan.png" "$work/b/modules/01/plan.png"
run RAYS_ENCODING=uint8
check "fixing the print fixes the run" [ "$status" -eq 0 ]

mkdir -p "$work/config" && echo "seed: 1" > "$work/config/floorcast.yaml"
status=0
make -C "$repo" --no-print-directory -f pipeline/floors.mk bundle-run deploy-run BUILD="$work/build" \
  FLOORS_DIR="$floors" BUILDING="$work/b/building.yaml" RUNTIME_BIN="$floors_tool" \
  RUNTIME_CONFIG="$work/config" DIST="$work/dist" VERSION=0.0.1 ROBOT="$work/robot" > "$work/out" 2>&1 || status=$?
cat "$work/out"
check "bundle and deploy of real artifacts succeed" [ "$status" -eq 0 ]
check "the deployed bundle verifies" "$repo/scripts/verify-bundle.sh" "$work/robot/current"
check "the deployed table opens" "$map_tools" info "$work/robot/current/floors/00/rays.h5"
finish
