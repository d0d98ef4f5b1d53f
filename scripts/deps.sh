#!/usr/bin/env bash
# Installs the Debian 12 packages floorcast builds and runs with, and does nothing when they are
# all present. As root it runs apt-get; otherwise it prints the exact command and fails.
# Arguments name extra packages for one target (scripts/deps.sh clang for `make fuzz`).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libembree-dev libtbb-dev
  libhdf5-dev libeigen3-dev libcli11-dev libyaml-cpp-dev
  # The compact ray tables' tiles (libzstd); raycast-gen-mpi and its mpirun test (OpenMPI).
  libzstd-dev libopenmpi-dev openmpi-bin
  libgtest-dev libgmock-dev libbenchmark-dev
  zlib1g-dev
  # map-tools: DXF drawings (dxflib, QCAD's reader; docs/map-preparation.md#dxf-drawings).
  libdxflib-dev
  libcpp-httplib-dev
  rsync
  # The cues' players (runtime/robot jukebox: aplay, espeak-ng); their test runs the real ones.
  alsa-utils espeak-ng
  # Tests only: the map console's browser test (runtime/console/tests/browser_test.py).
  python3 chromium-headless-shell
  # make package and its tests (tests/package): dpkg-shlibdeps (Depends), man pages from --help,
  # lintian, systemd-analyze and systemd-sysusers / systemd-tmpfiles (the maintainer scripts in a
  # dpkg --root install).
  dpkg-dev help2man lintian systemd
)
# Extra packages a target needs on top (e.g. `make fuzz`: clang for libFuzzer).
packages+=("$@")

# One dpkg-query for all packages (a call per package costs ~1.5 s, most of a no-op
# `make floors`); a package dpkg does not know is not printed, so it counts as missing.
installed=$(dpkg-query -W -f='${Package} ${Status}\n' "${packages[@]}" 2>/dev/null |
  awk '$NF == "installed" && $(NF-1) == "ok" { sub(/:.*/, "", $1); print $1 }' || true)
declare -A have=()
for p in $installed; do have[$p]=1; done
missing=()
for p in "${packages[@]}"; do
  [ -n "${have[$p]:-}" ] || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

cmd="apt-get install -y --no-install-recommends ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "floorcast needs these Debian packages: ${missing[*]}" >&2
  echo "run as root:  apt-get update && $cmd" >&2
  exit 1
fi
echo "deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
# shellcheck disable=SC2086
$cmd
