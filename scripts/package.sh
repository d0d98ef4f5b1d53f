#!/usr/bin/env bash
# package.sh — the Debian packages (docs/deployment.md#make-package), run by `make package`:
#   package.sh --build BUILD --out DIST [--lintian] [runtime|tools ...]   (default: both)
# Writes DIST/floorcast-runtime_VERSION_ARCH.deb and DIST/floorcast-tools_VERSION_ARCH.deb.
# What goes where is the CMake install() rules (packaging/CMakeLists.txt): each component is
# installed into a staging tree (stripped), then this adds what Debian wants beside the files
# (man pages from --help, copyright, changelog, md5sums, conffiles, the maintainer scripts,
# lintian overrides) and a control file whose Depends dpkg-shlibdeps computes from the
# binaries' real shared libraries, so `apt install ./floorcast-runtime_*.deb` brings them.
# --lintian: then run lintian on each package and fail on any tag it does not override.
set -euo pipefail
export LC_ALL=C
umask 022
die() { echo "package: $*" >&2; exit 1; }
build= out= lint=0 components=()
while [ $# -gt 0 ]; do
  case $1 in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --lintian) lint=1; shift ;;
    runtime | tools | tools-mpi) components+=("$1"); shift ;;
    *) die "unknown argument $1 (usage: package.sh --build BUILD --out DIST [--lintian] [runtime|tools|tools-mpi ...])" ;;
  esac
done
[ -n "$build" ] && [ -n "$out" ] || die "--build and --out are required"
if [ ${#components[@]} -eq 0 ]; then
  components=(runtime tools)
  # floorcast-tools-mpi when the build has raycast-gen-mpi (CMake found MPI: libopenmpi-dev).
  [ -x "$build/raycast-gen/raycast-gen-mpi" ] && components+=(tools-mpi)
fi
here=$(cd "$(dirname "$0")/.." && pwd)
pk=$here/packaging
[ -f "$build/CMakeCache.txt" ] || die "$build is not a configured build directory: run make"
for tool in dpkg-deb dpkg-shlibdeps help2man; do
  command -v $tool > /dev/null || die "$tool is missing: run make deps (scripts/deps.sh)"
done

version=$(sed -n 's/^project(floorcast VERSION \([0-9.]*\).*/\1/p' "$here/CMakeLists.txt")
[ -n "$version" ] || die "no VERSION in $here/CMakeLists.txt"
# The package's version is its changelog's; the two must agree.
changelog_version=$(sed -n '1s/^floorcast (\([^)]*\)).*/\1/p' "$pk/debian/changelog")
[ "$changelog_version" = "$version" ] ||
  die "packaging/debian/changelog is at '$changelog_version', the project at $version: add a changelog entry"
arch=$(dpkg --print-architecture)
maintainer=$(sed -n 's/^ -- \(.*>\)  .*/\1/p' "$pk/debian/changelog" | head -n 1)
mkdir -p "$out"
out=$(cd "$out" && pwd)  # dpkg-shlibdeps runs in a scratch directory below it

# Per package: the binaries, extra control fields, description.
declare -A binaries=([runtime]="floorcast lidar-bridge" [tools]="map-tools raycast-gen"
  [tools-mpi]="raycast-gen-mpi")
# systemd: the units, systemd-sysusers and systemd-tmpfiles (postinst).
# raycast-gen-mpi is started by raycast-gen (the same version) under mpirun (openmpi-bin).
declare -A depends_extra=([runtime]=", systemd" [tools]=""
  [tools-mpi]=", floorcast-tools (= $version), openmpi-bin")
# The cue players and rsync (make deploy copies bundles with it) are recommended: the runtime
# runs without them.
declare -A extra=(
  [runtime]="Recommends: alsa-utils, espeak-ng, rsync"
  [tools]="Suggests: floorcast-runtime, floorcast-tools-mpi"
  [tools-mpi]="Enhances: floorcast-tools")
declare -A summary=(
  [runtime]="robot runtime for a Roomba with an RPLIDAR: localization and navigation"
  [tools]="map preparation tools for floorcast: occupancy grids and ray tables"
  [tools-mpi]="MPI build of raycast-gen: ray tables cast by the ranks of an MPI job")
declare -A long=(
  [runtime]=" floorcast localizes an iRobot Roomba 500/600 with a Slamtec RPLIDAR A1
 by Monte Carlo Localization over precomputed, memory-mapped ray tables,
 plans routes across the modules of a building and drives them.
 .
 This package holds the runtime (floorcast) and lidar-bridge, a systemd
 unit that runs the robot with the options of /etc/floorcast/robot.yaml,
 udev rules naming the Roomba's and the LIDAR's USB serial adapters
 /dev/roomba and /dev/rplidar, and the default configurations. The maps
 come as a separate, verified data bundle (make deploy)."
  [tools]=" The offline toolchain of floorcast: map-tools turns CAD prints and
 polyline exports into occupancy grids and navigation polygons;
 raycast-gen precomputes the ray table that the runtime maps (Embree)."
  [tools-mpi]=" raycast-gen-mpi is raycast-gen linked with OpenMPI: started as
 mpirun -np N raycast-gen ..., raycast-gen re-executes it, the ranks cast
 the bands of tiles of a compact table and rank 0 writes one rays.h5, the
 same bytes as one process writes. For sites that outgrow one machine;
 see /usr/share/doc/floorcast-tools-mpi/scaling.md.")

debs=()
for comp in "${components[@]}"; do
  pkg=floorcast-$comp
  stage=$out/.stage-$pkg
  rm -rf "$stage"
  DESTDIR=$stage cmake --install "$build" --component "$comp" --prefix /usr --strip > /dev/null ||
    die "cmake --install --component $comp failed (is everything built? make)"
  for b in ${binaries[$comp]}; do
    [ -x "$stage/usr/bin/$b" ] || die "$b was not installed into the $pkg tree"
  done

  # Man pages from each command's --help and --version (Debian policy 12.1: one per command).
  mkdir -p "$stage/usr/share/man/man1"
  for b in ${binaries[$comp]}; do
    help2man --no-info --no-discard-stderr --section=1 --source="floorcast $version" \
      --name="$(sed -n "s/^$b: *//p" <<< "floorcast: the floorcast robot runtime (subcommands: run, service, ports, ...)
lidar-bridge: send RPLIDAR A1 scans as UDP datagrams to the floorcast runtime
map-tools: prepare floorcast maps: occupancy grids, navigation polygons, ROS maps
raycast-gen: precompute the floorcast ray table of an occupancy grid
raycast-gen-mpi: raycast-gen's MPI build, which raycast-gen runs under mpirun")" \
      "$stage/usr/bin/$b" > "$stage/usr/share/man/man1/$b.1" 2> "$out/.help2man.log" ||
      die "help2man $b failed: $(cat "$out/.help2man.log")"
    gzip -9n "$stage/usr/share/man/man1/$b.1"
  done
  rm -f "$out/.help2man.log"

  doc=$stage/usr/share/doc/$pkg
  mkdir -p "$doc" "$stage/usr/share/lintian/overrides"
  cp "$pk/debian/copyright" "$doc/copyright"
  gzip -9nc "$pk/debian/changelog" > "$doc/changelog.gz"
  if [ -f "$pk/debian/$comp/lintian-overrides" ]; then
    cp "$pk/debian/$comp/lintian-overrides" "$stage/usr/share/lintian/overrides/$pkg"
  else
    rmdir -p --ignore-fail-on-non-empty "$stage/usr/share/lintian/overrides"
  fi

  # Depends: the packages of the binaries' shared libraries. dpkg-shlibdeps reads a source
  # package's debian/control; a minimal one in a scratch directory stands in for it.
  shl=$out/.shlibdeps-$pkg
  rm -rf "$shl"
  mkdir -p "$shl/debian"
  printf 'Source: floorcast\n\nPackage: %s\nArchitecture: any\n' "$pkg" > "$shl/debian/control"
  elf=()
  for b in ${binaries[$comp]}; do elf+=("$(cd "$stage" && pwd)/usr/bin/$b"); done
  depends=$(cd "$shl" && dpkg-shlibdeps -O "${elf[@]}" 2> "$shl/log") ||
    die "dpkg-shlibdeps failed: $(cat "$shl/log")"
  depends=${depends#shlibs:Depends=}${depends_extra[$comp]}
  rm -rf "$shl"
  [ -n "$depends" ] || die "dpkg-shlibdeps found no shared libraries for $pkg"

  # What dh_strip also removes: the compiler's version notes (lintian: binary-has-unneeded-section).
  for b in ${binaries[$comp]}; do
    strip --remove-section=.comment --remove-section=.note "$stage/usr/bin/$b"
  done
  mkdir -p "$stage/DEBIAN"
  for s in postinst prerm postrm; do
    if [ -f "$pk/debian/$comp/$s" ]; then install -m 0755 "$pk/debian/$comp/$s" "$stage/DEBIAN/$s"; fi
  done
  if [ -d "$stage/etc" ]; then
    (cd "$stage" && find etc -type f | sort | sed 's|^|/|') > "$stage/DEBIAN/conffiles"
  fi
  (cd "$stage" && find . -path ./DEBIAN -prune -o -type f -print | sed 's|^\./||' | sort |
    xargs -d '\n' md5sum) > "$stage/DEBIAN/md5sums"
  find "$stage" -type d -exec chmod 0755 {} +
  size=$(du -sk --exclude=DEBIAN "$stage" | cut -f1)
  {
    echo "Package: $pkg"
    echo "Version: $version"
    echo "Architecture: $arch"
    echo "Maintainer: $maintainer"
    echo "Installed-Size: $size"
    echo "Depends: $depends"
    echo "${extra[$comp]}"
    echo "Section: misc"
    echo "Priority: optional"
    echo "Description: ${summary[$comp]}"
    echo "${long[$comp]}"
  } > "$stage/DEBIAN/control"

  deb=$out/${pkg}_${version}_${arch}.deb
  dpkg-deb --root-owner-group -Zxz --build "$stage" "$deb.tmp" > /dev/null
  mv -f "$deb.tmp" "$deb"
  rm -rf "$stage"
  echo "package: $deb ($(du -h "$deb" | cut -f1); Depends: $depends)"
  debs+=("$deb")
done
if [ "$lint" = 1 ]; then
  command -v lintian > /dev/null || die "lintian is missing: run make deps (scripts/deps.sh)"
  # One run for all (most of lintian's time is its start). An error or a warning fails; info
  # tags are shown. Every tag left is overridden, with its reason, in
  # packaging/debian/COMPONENT/lintian-overrides.
  lintian --fail-on error,warning --display-info "${debs[@]}" || die "lintian: tags above"
  echo "package: lintian clean (${debs[*]##*/})"
fi
