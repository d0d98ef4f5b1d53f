#!/usr/bin/env bash
# `make bundle` -> `make deploy` to a local directory -> verification, and what verification must
# catch: a modified file, a missing file, an unexpected file, a malformed manifest. Floors are
# built by the stand-in tools (the bundle does not look inside them); the "runtime" is a real
# dynamic executable (floors-tool) so the shared-library listing is exercised.
#   bundle_test.sh REPO FLOORS_TOOL FAKE_TOOL
repo=$1 floors_tool=$2 fake=$3
. "$repo/tests/pipeline/lib.sh"

cp -r "$repo/tests/pipeline/fixture" "$work/b"
mkdir -p "$work/config"
echo "particles: 500" > "$work/config/floorcast.yaml"
mk() {
  status=0
  local goal=$1
  shift
  make -C "$repo" --no-print-directory -f pipeline/floors.mk "$goal" BUILD="$work/build" \
    FLOORS_DIR="$work/floors" BUILDING="$work/b/building.yaml" MAP_TOOLS="$fake" RAYCAST_GEN="$fake" \
    FLOORS_TOOL="$floors_tool" RUNTIME_BIN="$floors_tool" RUNTIME_CONFIG="$work/config" \
    SOUNDS="$repo/data/sounds" DIST="$work/dist" VERSION=9.9.9 "$@" > "$work/out" 2>&1 || status=$?
}

mk bundle-run
check "bundling before make floors is refused" [ "$status" -ne 0 ]
check "... saying what to run" contains "$work/out" "run make floors"

mk floors-run
check "floors for the bundle" [ "$status" -eq 0 ]
mk bundle-run
cat "$work/out"
b=$work/dist/floorcast-bundle-9.9.9
check "make bundle succeeds" [ "$status" -eq 0 ]
check "the tar exists" test -f "$b.tar"
check "the tar holds the manifest" bash -c "tar -tf '$b.tar' | grep -qx 'floorcast-bundle-9.9.9/MANIFEST.sha256'"
check "the bundle holds the runtime, tables, sources, config and sounds" test -x "$b/bin/floorcast" -a -f "$b/floors/01/rays.h5" \
  -a -f "$b/floors/00/navmesh.h5" -a -f "$b/data/modules/01/plan.png" -a -f "$b/data/building.yaml" \
  -a -f "$b/config/floorcast.yaml" -a -f "$b/sounds/progress-100.wav" -a -x "$b/bin/verify-bundle.sh"
check "BUNDLE.txt lists the runtime's shared libraries" grep -q "libstdc++" "$b/BUNDLE.txt"
check "BUNDLE.txt records the table options" grep -q "^rays encoding uint16" "$b/BUNDLE.txt"
check "the manifest covers every file" [ "$(wc -l < "$b/MANIFEST.sha256")" -eq "$(find "$b" -type f ! -name MANIFEST.sha256 | wc -l)" ]
check "the manifest is sha256sum's format" bash -c "cd '$b' && sha256sum --check --strict --quiet MANIFEST.sha256"
check "the bundled sources still load as a building" "$floors_tool" plan --building "$b/data/building.yaml" --out "$work/reload"

mk bundle-run
check "a second bundle with nothing changed is up to date" contains "$work/out" "is up to date"
touch "$work/floors/01/rays.h5"
mk bundle-run
check "a newer table makes a new bundle" grep -q "^bundle: .*floorcast-bundle-9.9.9.tar" "$work/out"

robot=$work/robot
mk deploy-run ROBOT="$robot"
cat "$work/out"
check "deploy to a local directory succeeds" [ "$status" -eq 0 ]
check "... verified on arrival" contains "$work/out" "verify-bundle: $robot/floorcast-bundle-9.9.9.incoming: OK"
check "... and current points at it" [ "$(readlink "$robot/current")" = floorcast-bundle-9.9.9 ]
check "the deployed copy verifies" "$repo/scripts/verify-bundle.sh" "$robot/current"
d=$robot/floorcast-bundle-9.9.9

expect_refused() {  # expect_refused DESCRIPTION MESSAGE
  local out
  out=$("$repo/scripts/verify-bundle.sh" "$d" 2>&1) && { echo "FAIL - $1: accepted"; fails=$((fails + 1)); return; }
  if [[ $out == *"$2"* ]]; then echo "ok   - $1 ($out)"; else echo "FAIL - $1: said '$out'"; fails=$((fails + 1)); fi
}
cp "$d/floors/00/rays.h5" "$work/saved"
printf '\x01' | dd of="$d/floors/00/rays.h5" bs=1 seek=5000 conv=notrunc status=none
expect_refused "a tampered table is detected" "floors/00/rays.h5 does not match MANIFEST.sha256"
cp "$work/saved" "$d/floors/00/rays.h5"
check "the restored table verifies again" "$repo/scripts/verify-bundle.sh" "$d"

printf 'x' >> "$d/config/floorcast.yaml"
expect_refused "an edited configuration is detected" "config/floorcast.yaml does not match"
mk deploy-run ROBOT="$robot"
check "redeploying repairs the bundle" [ "$status" -eq 0 ]
check "... which verifies again" "$repo/scripts/verify-bundle.sh" "$d"

rm "$d/sounds/lost.wav"
expect_refused "a missing file is detected" "sounds/lost.wav is missing"
mk deploy-run ROBOT="$robot"

echo extra > "$d/floors/00/extra.bin"
expect_refused "an unexpected file is detected" "floors/00/extra.bin is not in MANIFEST.sha256"
rm "$d/floors/00/extra.bin"

ln -s /etc/passwd "$d/data/link"
expect_refused "a symbolic link is refused" "data/link is not a regular file"
rm "$d/data/link"

cp "$d/MANIFEST.sha256" "$work/manifest"
sed -i '1s/^\(.\{64\}\)  /\1  ..\//' "$d/MANIFEST.sha256"
expect_refused "a manifest path escaping the bundle is refused" "names a path outside the bundle"
cp "$work/manifest" "$d/MANIFEST.sha256"
sed -i '2s/^./Z/' "$d/MANIFEST.sha256"
expect_refused "a malformed manifest line is refused" "line 2 is malformed"
cp "$work/manifest" "$d/MANIFEST.sha256"
grep -v ' bin/floorcast$' "$work/manifest" > "$d/MANIFEST.sha256"
expect_refused "a manifest without the runtime is refused" "does not list bin/floorcast"
cp "$work/manifest" "$d/MANIFEST.sha256"
rm "$d/MANIFEST.sha256"
expect_refused "a bundle without a manifest is refused" "MANIFEST.sha256 is missing"
cp "$work/manifest" "$d/MANIFEST.sha256"
check "the bundle verifies once restored" "$repo/scripts/verify-bundle.sh" "$d"

# The remote path (ROBOT=user@host:/path) with a stand-in ssh that runs the command here: the
# same rsync-over-ssh and remote verification commands as on a real robot.
mkdir -p "$work/fakebin"
cat > "$work/fakebin/ssh" <<'SSH'
#!/usr/bin/env bash
# ssh [-o opt]... [-l user] host command... -> runs command locally, logging the host.
while [ $# -gt 0 ]; do
  case $1 in
    -o | -l | -p) shift 2 ;;
    -*) shift ;;
    *) break ;;
  esac
done
host=$1
shift
echo "$host $*" >> "$FAKE_SSH_LOG"
exec bash -c "$*"
SSH
chmod +x "$work/fakebin/ssh"
export FAKE_SSH_LOG=$work/ssh.log
PATH="$work/fakebin:$PATH" mk deploy-run ROBOT="robot@roomba.local:$work/remote"
cat "$work/out"
check "deploy over (stand-in) ssh succeeds" [ "$status" -eq 0 ]

check "... copying through ssh (rsync passes the user with -l)" grep -q "^roomba.local rsync --server" "$FAKE_SSH_LOG"
check "... verifying on the robot" grep -q "^robot@roomba.local bash .*verify-bundle.sh" "$FAKE_SSH_LOG"
check "... and switching current there" [ "$(readlink "$work/remote/current")" = floorcast-bundle-9.9.9 ]
check "the remote copy verifies" "$repo/scripts/verify-bundle.sh" "$work/remote/current"

mk deploy-run ROBOT=""
check "deploy without ROBOT is refused" [ "$status" -ne 0 ]
check "... saying how to set it" contains "$work/out" "set ROBOT=user@host:/path"

mk bundle-run RUNTIME_BIN="$work/none"
check "a missing runtime binary is refused" contains "$work/out" "runtime binary $work/none not found"
# Without VERSION the bundle is named after the project version in CMakeLists.txt.
expected=$(sed -n 's/^project(floorcast VERSION \([0-9.]*\).*/\1/p' "$repo/CMakeLists.txt")
status=0
make -C "$repo" --no-print-directory -f pipeline/floors.mk bundle-run BUILD="$work/build" \
  FLOORS_DIR="$work/floors" BUILDING="$work/b/building.yaml" RUNTIME_BIN="$floors_tool" \
  RUNTIME_CONFIG="$work/config" SOUNDS="$repo/data/sounds" DIST="$work/dist" BUNDLE_TAR=0 > "$work/out" 2>&1 || status=$?
check "the default version is the project's ($expected)" test -f "$work/dist/floorcast-bundle-$expected/MANIFEST.sha256"
check "BUNDLE_TAR=0 makes no tar" test ! -e "$work/dist/floorcast-bundle-$expected.tar"
finish
