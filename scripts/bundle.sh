#!/usr/bin/env bash
# bundle.sh — the robot bundle (docs/deployment.md), run by `make bundle`:
#   bundle.sh --floors build/floors --building data/building.yaml --runtime build/runtime/floorcast \
#             --config runtime/config --sounds data/sounds --version 0.1.0 --out dist [--no-tar]
# --config takes a file, a directory, or "runtime-defaults": then config/mcl.yaml is the runtime's
# own effective configuration (`floorcast replay --print-config`), which its --config reads back.
# Writes OUT/floorcast-bundle-VERSION/ (hard links where possible) and
# OUT/floorcast-bundle-VERSION.tar, with MANIFEST.sha256 (sha256sum format) over every file and
# BUNDLE.txt (version, commit, modules, table encoding, the runtime's shared libraries).
set -euo pipefail
export LC_ALL=C
die() { echo "bundle: $*" >&2; exit 1; }
floors= building= runtime= config= sounds= version= out= tar=1
while [ $# -gt 0 ]; do
  case $1 in
    --floors) floors=$2; shift 2 ;;
    --building) building=$2; shift 2 ;;
    --runtime) runtime=$2; shift 2 ;;
    --config) config=$2; shift 2 ;;
    --sounds) sounds=$2; shift 2 ;;
    --version) version=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --no-tar) tar=0; shift ;;
    *) die "unknown option $1" ;;
  esac
done
for v in floors building runtime config sounds version out; do
  [ -n "${!v}" ] || die "--$v is required"
done
here=$(cd "$(dirname "$0")" && pwd)

[ -f "$building" ] || die "$building not found"
[ -x "$runtime" ] && [ -f "$runtime" ] || die "runtime binary $runtime not found: build it first (make)"
[ "$config" = runtime-defaults ] || [ -e "$config" ] || die "runtime configuration $config not found (set RUNTIME_CONFIG=file-or-dir)"
ls "$sounds"/*.wav > /dev/null 2>&1 || die "no sound files (*.wav) in $sounds"
plan=$floors/.plan.mk
[ -f "$plan" ] || die "$floors has no module plan: run make floors first"
[ "$plan" -nt "$building" ] || [ ! "$building" -nt "$plan" ] || die "$building changed since the last make floors: run make floors"

# Every module of building.yaml must be built, and none may have failed.
modules=$(sed -n 's/^FLOORS_ALL := //p' "$plan")
[ -n "$modules" ] || die "$plan lists no modules"
for nn in $modules; do
  ! ls "$floors/$nn"/FAILED.* > /dev/null 2>&1 || die "module $nn failed in the last make floors: $(cat "$floors/$nn"/FAILED.*)"
  for f in grid.h5 rays.h5; do
    [ -f "$floors/$nn/$f" ] || die "module $nn has no $f: run make floors"
  done
  [ "$floors/$nn/rays.h5" -nt "$floors/$nn/grid.h5" ] || die "module $nn: rays.h5 is older than grid.h5: run make floors"
done

name=floorcast-bundle-$version
mkdir -p "$out"

# Up to date when the bundle (and its tar) is newer than everything it is made of: then deploy
# does not hash and pack gigabytes again.
inputs=("$runtime" "$here/bundle.sh" "$here/verify-bundle.sh" "$building" "$plan" "$sounds"/*.wav)
for nn in $modules; do
  inputs+=($(sed -n "s/^FLOORS_\(PLAN\|WALLS\|BOUNDARY\)_${nn} := //p" "$plan"))
  for f in grid.h5 grid.yaml grid.pgm navmesh.h5 rays.h5; do
    [ -f "$floors/$nn/$f" ] && inputs+=("$floors/$nn/$f")
  done
done
[ "$config" = runtime-defaults ] || inputs+=($(find "$config" -type f))
stamp=$out/$name/MANIFEST.sha256
if [ -f "$stamp" ] && { [ "$tar" = 0 ] || [ "$out/$name.tar" -nt "$stamp" ]; } &&
   [ -z "$(find "${inputs[@]}" -newer "$stamp" -print -quit)" ]; then
  echo "bundle: $out/$name is up to date"
  exit 0
fi
stage=$out/.$name.staging
rm -rf "$stage"
mkdir -p "$stage/bin" "$stage/data" "$stage/floors" "$stage/config" "$stage/sounds"
put() {  # put SRC DEST: hard link when possible (same file system, no copy), else copy
  mkdir -p "$(dirname "$2")"
  ln "$1" "$2" 2> /dev/null || cp -p "$1" "$2"
}
put "$runtime" "$stage/bin/floorcast"
cp "$here/verify-bundle.sh" "$stage/bin/verify-bundle.sh"
chmod +x "$stage/bin/verify-bundle.sh"

# building.yaml and the sources it names, at the same relative paths (the manifest parser
# checks that they exist).
bdir=$(cd "$(dirname "$building")" && pwd)
put "$building" "$stage/data/building.yaml"
for nn in $modules; do
  for kind in PLAN WALLS BOUNDARY; do
    src=$(sed -n "s/^FLOORS_${kind}_${nn} := //p" "$plan")
    [ -n "$src" ] || continue
    case $src in
      "$bdir"/*) put "$src" "$stage/data/${src#"$bdir"/}" ;;
      *) die "module $nn: $src lies outside $bdir; the bundle keeps paths relative to building.yaml" ;;
    esac
  done
  for f in grid.h5 grid.yaml grid.pgm navmesh.h5 rays.h5; do
    [ -f "$floors/$nn/$f" ] && put "$floors/$nn/$f" "$stage/floors/$nn/$f"
  done
done
if [ "$config" = runtime-defaults ]; then
  "$stage/bin/floorcast" replay --print-config > "$stage/config/mcl.yaml" 2> "$out/.$name.config.log" ||
    die "the runtime could not print its configuration ($(cat "$out/.$name.config.log")); set RUNTIME_CONFIG"
  rm -f "$out/.$name.config.log"
elif [ -d "$config" ]; then
  (cd "$config" && find . -type f) | while read -r f; do put "$config/$f" "$stage/config/$f"; done
else
  put "$config" "$stage/config/$(basename "$config")"
fi
for f in "$sounds"/*.wav; do put "$f" "$stage/sounds/$(basename "$f")"; done

{
  echo "floorcast bundle $version"
  echo "commit: $(git -C "$here/.." describe --always --dirty --abbrev=40 2> /dev/null || echo unknown)"
  echo "created: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "building: $(sed -n 's/^name: *//p' "$building" | head -n 1) ($(echo $modules | wc -w) modules: $modules)"
  [ -f "$floors/rays.params" ] && sed 's/^/rays /' "$floors/rays.params"
  echo "runtime: bin/floorcast"
  [ "$config" = runtime-defaults ] && echo "config: config/mcl.yaml = the runtime's defaults (floorcast replay --print-config)"
  if ldd "$stage/bin/floorcast" > /dev/null 2>&1; then
    echo "runtime shared libraries (ldd on the build machine; the robot needs them installed):"
    ldd "$stage/bin/floorcast" | sed 's/ (0x[0-9a-f]*)$//; s/^[[:space:]]*/  /'
  else
    echo "runtime shared libraries: none (statically linked)"
  fi
} > "$stage/BUNDLE.txt"

(cd "$stage" && find . -type f | sed 's|^\./||' | sort | xargs -d '\n' sha256sum) > "$out/.$name.manifest"
mv "$out/.$name.manifest" "$stage/MANIFEST.sha256"
"$stage/bin/verify-bundle.sh" "$stage" > /dev/null

rm -rf "${out:?}/$name"
mv "$stage" "$out/$name"
if [ "$tar" = 1 ]; then
  tar --sort=name --owner=0 --group=0 --numeric-owner -cf "$out/$name.tar.tmp" -C "$out" "$name"
  mv -f "$out/$name.tar.tmp" "$out/$name.tar"
  echo "bundle: $out/$name.tar ($(du -h "$out/$name.tar" | cut -f1), $(wc -l < "$out/$name/MANIFEST.sha256") files; unpacked in $out/$name/)"
else
  echo "bundle: $out/$name/ ($(du -sh "$out/$name" | cut -f1), $(wc -l < "$out/$name/MANIFEST.sha256") files)"
fi
