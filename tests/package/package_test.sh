#!/usr/bin/env bash
# The Debian packages end to end (issue 17; docs/deployment.md#make-package), one step per ctest:
#   package_test.sh build|lintian|contents|install|deploy REPO BUILD WORK
# build makes both packages in WORK/dist (the fixture of the others); lintian checks them;
# contents reads them with dpkg-deb -c / -I; install puts them into a throw-away root with
# dpkg --root (maintainer scripts included), compares Depends with ldd, runs the installed
# programs, verifies the units (systemd-analyze) and the udev rules, and purges; deploy runs
# `make deploy ROBOT_ROOT=DIR` with a hand-made bundle.
set -euo pipefail
unset MAKEFLAGS MFLAGS MAKELEVEL MAKEOVERRIDES || true
step=$1 repo=$2 build=$3 work=$4
export LC_ALL=C
dist=$work/dist
version=$(sed -n 's/^project(floorcast VERSION \([0-9.]*\).*/\1/p' "$repo/CMakeLists.txt")
arch=$(dpkg --print-architecture)
runtime=$dist/floorcast-runtime_${version}_${arch}.deb
tools=$dist/floorcast-tools_${version}_${arch}.deb
# floorcast-tools-mpi: only from a build with raycast-gen-mpi (MPI found at configure time).
mpi=$dist/floorcast-tools-mpi_${version}_${arch}.deb
with_mpi() { [ -x "$build/raycast-gen/raycast-gen-mpi" ]; }
. "$(dirname "${BASH_SOURCE[0]}")/../check.sh"
has_line() { grep -qxF -- "$2" <<< "$1"; }
# The package names of a Depends field, alternatives included, without versions.
dep_names() { tr ',|' '\n\n' <<< "$1" | sed 's/(.*)//; s/:.*//; s/[[:space:]]//g' | sed '/^$/d' | sort -u; }
need_packages() {
  for d in "$runtime" "$tools"; do [ -f "$d" ] || { echo "FAIL - $d missing (package.build failed?)"; exit 1; }; done
}

# ldd BINARY against DEPENDS (check_depends.py says how).
check_libraries() {
  local out status=0
  out=$(python3 "$repo/tests/package/check_depends.py" "$1" "$2") || status=$?
  echo "$out"
  check "$(basename "$1"): every library ldd shows comes with Depends" [ "$status" -eq 0 ]
}

# dpkg --root and the maintainer scripts' chown need root (the brief's CI runs as root).
need_root() {
  if [ "$(id -u)" != 0 ]; then echo "skip - $step needs root (dpkg --root, chown)"; exit 77; fi
}

install_root() {  # install_root DIR DEB...: dpkg --root with the maintainer scripts run here
  local root=$1
  shift
  rm -rf "$root"
  mkdir -p "$root/var/lib/dpkg/info" "$root/var/lib/dpkg/updates"
  : > "$root/var/lib/dpkg/status"
  dpkg --root="$root" --force-script-chrootless --force-depends -i "$@" > "$work/dpkg.log" 2>&1
}

case $step in
  build)
    rm -rf "$dist"
    "$repo/scripts/package.sh" --build "$build" --out "$dist"
    check "floorcast-runtime was built" test -f "$runtime"
    check "floorcast-tools was built" test -f "$tools"
    if with_mpi; then check "floorcast-tools-mpi was built" test -f "$mpi"; fi
    ;;

  lintian)
    need_packages
    if ! command -v lintian > /dev/null; then
      echo "FAIL - lintian is not installed (scripts/deps.sh installs it)"
      exit 1
    fi
    check "lintian: no error or warning, every other tag overridden with its reason" \
      lintian --fail-on error,warning,info "$runtime" "$tools" $(with_mpi && echo "$mpi")
    ;;

  contents)
    need_packages
    for deb in "$runtime" "$tools"; do
      pkg=$(basename "$deb" | cut -d_ -f1)
      check "$pkg: Package" [ "$(dpkg-deb -f "$deb" Package)" = "$pkg" ]
      check "$pkg: Version is the project's ($version)" [ "$(dpkg-deb -f "$deb" Version)" = "$version" ]
      check "$pkg: Architecture" [ "$(dpkg-deb -f "$deb" Architecture)" = "$arch" ]
      check "$pkg: a Maintainer and a Description" test -n "$(dpkg-deb -f "$deb" Maintainer)" -a -n "$(dpkg-deb -f "$deb" Description)"
      listing=$(dpkg-deb -c "$deb")
      check "$pkg: every file belongs to root:root" bash -c "! awk '\$2 != \"root/root\"' <<< \"\$1\" | grep -q ." _ "$listing"
      check "$pkg: nothing under /usr/local, /opt or /home" bash -c "! grep -Eq ' \\./(usr/local|opt|home)/' <<< \"\$1\"" _ "$listing"
      check "$pkg: copyright and changelog" bash -c "grep -q ' ./usr/share/doc/$pkg/copyright\$' <<< \"\$1\" && grep -q ' ./usr/share/doc/$pkg/changelog.gz\$' <<< \"\$1\"" _ "$listing"
      files=$(awk '$1 !~ /^d/ { print $1, $6 }' <<< "$listing")
      while read -r mode path; do
        case $path in
          ./usr/bin/*) want=-rwxr-xr-x ;;
          *) want=-rw-r--r-- ;;
        esac
        [ "$mode" = "$want" ] || { echo "FAIL - $pkg: $path has mode $mode, not $want"; fails=$((fails + 1)); }
      done <<< "$files"
    done

    files=$(dpkg-deb -c "$runtime" | awk '$1 !~ /^d/ { print $6 }' | sed 's|^\.||')
    for f in /usr/bin/floorcast /usr/bin/lidar-bridge /etc/floorcast/robot.yaml /etc/floorcast/lidar-bridge.conf \
      /lib/systemd/system/floorcast.service /lib/systemd/system/lidar-bridge.service \
      /lib/udev/rules.d/60-floorcast.rules /usr/lib/sysusers.d/floorcast-runtime.conf \
      /usr/lib/tmpfiles.d/floorcast-runtime.conf /usr/share/man/man1/floorcast.1.gz \
      /usr/share/man/man1/lidar-bridge.1.gz /usr/share/doc/floorcast-runtime/deployment.md; do
      check "floorcast-runtime holds $f" has_line "$files" "$f"
    done
    for c in "$repo"/runtime/config/*.yaml; do
      check "floorcast-runtime holds the default config $(basename "$c")" has_line "$files" "/usr/share/floorcast/config/$(basename "$c")"
    done
    check "floorcast-runtime: only FHS places" bash -c "! grep -Ev '^/(usr/bin|usr/share/(floorcast|doc/floorcast-runtime|man/man1|lintian/overrides)|etc/floorcast|lib/systemd/system|lib/udev/rules.d|usr/lib/(sysusers|tmpfiles).d)/' <<< \"\$1\"" _ "$files"
    check "floorcast-runtime holds no toolchain program" bash -c "! grep -Eq 'map-tools|raycast-gen' <<< \"\$1\"" _ "$files"
    check "floorcast-runtime: the files below /etc are its conffiles" \
      [ "$(dpkg-deb -I "$runtime" conffiles)" = "$(printf '/etc/floorcast/lidar-bridge.conf\n/etc/floorcast/robot.yaml')" ]
    for s in postinst prerm postrm; do
      check "floorcast-runtime has its $s" bash -c "dpkg-deb -I '$runtime' $s | head -n 1 | grep -qx '#!/bin/sh'"
    done
    depends=$(dep_names "$(dpkg-deb -f "$runtime" Depends)")
    for d in libhdf5-103-1 libyaml-cpp0.7 libstdc++6 libc6 libcpp-httplib0.11 systemd; do
      check "floorcast-runtime Depends on $d" has_line "$depends" "$d"
    done
    check "floorcast-runtime Depends on nothing of the toolchain (OpenCV, CGAL's GMP, Embree)" \
      bash -c "! grep -Eq 'opencv|gmp|mpfr|embree|tbb' <<< \"\$1\"" _ "$depends"

    files=$(dpkg-deb -c "$tools" | awk '$1 !~ /^d/ { print $6 }' | sed 's|^\.||')
    for f in /usr/bin/map-tools /usr/bin/raycast-gen /usr/share/man/man1/map-tools.1.gz \
      /usr/share/doc/floorcast-tools/map-preparation.md /usr/share/doc/floorcast-tools/raycast.md; do
      check "floorcast-tools holds $f" has_line "$files" "$f"
    done
    check "floorcast-tools has no conffiles and no maintainer scripts" bash -c "! dpkg-deb -I '$tools' conffiles postinst > /dev/null 2>&1"
    depends=$(dep_names "$(dpkg-deb -f "$tools" Depends)")
    for d in libembree3-3 libopencv-core406 libhdf5-103-1 libtbb12; do
      check "floorcast-tools Depends on $d" has_line "$depends" "$d"
    done
    check "floorcast-tools Depends on no MPI (raycast-gen runs without it)" \
      bash -c "! grep -q 'mpi' <<< \"\$1\"" _ "$depends"
    if with_mpi; then
      files=$(dpkg-deb -c "$mpi" | awk '$1 !~ /^d/ { print $6 }' | sed 's|^\.||')
      for f in /usr/bin/raycast-gen-mpi /usr/share/man/man1/raycast-gen-mpi.1.gz \
        /usr/share/doc/floorcast-tools-mpi/scaling.md; do
        check "floorcast-tools-mpi holds $f" has_line "$files" "$f"
      done
      depends=$(dep_names "$(dpkg-deb -f "$mpi" Depends)")
      for d in floorcast-tools openmpi-bin libopenmpi3; do
        check "floorcast-tools-mpi Depends on $d" has_line "$depends" "$d"
      done
      check "floorcast-tools-mpi needs the same floorcast-tools" \
        bash -c "grep -qF 'floorcast-tools (= $version)' <<< \"\$1\"" _ "$(dpkg-deb -f "$mpi" Depends)"
    fi
    ;;

  install)
    need_packages
    need_root
    root=$work/root
    check "dpkg --root installs both packages, maintainer scripts included" install_root "$root" "$runtime" "$tools"
    cat "$work/dpkg.log"
    check "... and configures them" bash -c "dpkg --root='$root' -s floorcast-runtime floorcast-tools | grep -c '^Status: install ok installed' | grep -qx 2"
    for f in robot.yaml lidar-bridge.conf; do
      check "/etc/floorcast/$f is the repository's" cmp "$root/etc/floorcast/$f" "$repo/packaging/etc/$f"
    done
    check "the units are the repository's" cmp "$root/lib/systemd/system/floorcast.service" "$repo/packaging/systemd/floorcast.service"
    check "the udev rules are the repository's" cmp "$root/lib/udev/rules.d/60-floorcast.rules" "$repo/packaging/udev/60-floorcast.rules"
    for c in "$repo"/runtime/config/*.yaml; do
      check "config $(basename "$c") is the repository's" cmp "$root/usr/share/floorcast/config/$(basename "$c")" "$c"
    done

    # The maintainer scripts' user and directories.
    pw=$(grep '^floorcast:' "$root/etc/passwd" || true)
    check "postinst made the system user floorcast (home /var/lib/floorcast, no login)" \
      bash -c "[[ '$pw' =~ ^floorcast:x:[0-9]+:[0-9]+:[^:]*:/var/lib/floorcast:/usr/sbin/nologin$ ]]"
    uid=$(cut -d: -f3 <<< "$pw")
    check "... a system UID (below 1000)" [ "${uid:-1000}" -lt 1000 ]
    check "... in the dialout group" grep -Eq '^dialout:[^:]*:[0-9]+:(.*,)?floorcast(,.*)?$' "$root/etc/group"
    check "... and the audio group" grep -Eq '^audio:[^:]*:[0-9]+:(.*,)?floorcast(,.*)?$' "$root/etc/group"
    check "/var/lib/floorcast belongs to floorcast" [ "$(stat -c %u "$root/var/lib/floorcast")" = "$uid" ]
    check "/var/lib/floorcast/bundles belongs to root" [ "$(stat -c %u:%a "$root/var/lib/floorcast/bundles")" = 0:755 ]

    # The installed programs and their libraries.
    check "the installed floorcast --version" [ "$("$root/usr/bin/floorcast" --version)" = "floorcast $version" ]
    check "the installed lidar-bridge --version" [ "$("$root/usr/bin/lidar-bridge" --version)" = "lidar-bridge $version" ]
    check "the installed map-tools runs" "$root/usr/bin/map-tools" --help > /dev/null
    check "the installed binaries are stripped and have no RUNPATH" \
      bash -c "! readelf -d '$root/usr/bin/floorcast' '$root/usr/bin/map-tools' | grep -Eq 'RUNPATH|RPATH' && ! readelf -S '$root/usr/bin/floorcast' | grep -q '\.symtab'"
    check_libraries "$root/usr/bin/floorcast" "$(dpkg-deb -f "$runtime" Depends)"
    check_libraries "$root/usr/bin/lidar-bridge" "$(dpkg-deb -f "$runtime" Depends)"
    check_libraries "$root/usr/bin/raycast-gen" "$(dpkg-deb -f "$tools" Depends)"
    out=$("$root/usr/bin/floorcast" service --config "$root/etc/floorcast/robot.yaml" --dry-run 2>&1 || true)
    echo "$out"
    check "the shipped robot.yaml is accepted: the service runs floorcast run on the deployed bundle" \
      bash -c "[[ \"\$1\" == 'floorcast run --bundle /var/lib/floorcast/bundles/current --roomba /dev/roomba --lidar serial:/dev/rplidar '* ]]" _ "$out"

    # The units: what the issue asks of them, then systemd-analyze verify on the installed root.
    unit=$root/lib/systemd/system/floorcast.service
    for line in "User=floorcast" "SupplementaryGroups=dialout audio" "Restart=on-failure" "RestartSec=5s" \
      "StartLimitBurst=5" "KillSignal=SIGTERM" "TimeoutStopSec=10s" "StandardError=journal" \
      "ExecStart=/usr/bin/floorcast service --config /etc/floorcast/robot.yaml"; do
      check "floorcast.service: $line" grep -qxF "$line" "$unit"
    done
    for line in "User=floorcast" "SupplementaryGroups=dialout" "Restart=on-failure" "KillSignal=SIGTERM" \
      "EnvironmentFile=/etc/floorcast/lidar-bridge.conf"; do
      check "lidar-bridge.service: $line" grep -qxF "$line" "$root/lib/systemd/system/lidar-bridge.service"
    done
    if ! command -v systemd-analyze > /dev/null || ! systemd-analyze --version > /dev/null 2>&1; then
      echo "skip - systemd-analyze is not runnable here: the units are not verified"
    else
      # The root stands for a robot with systemd installed (floorcast-runtime Depends on it):
      # systemd's own units, for the targets the service is ordered against.
      cp -an /lib/systemd/system/. "$root/lib/systemd/system/"
      verify() {  # verify UNIT...: systemd-analyze prints nothing for a unit it fully accepts
        (cd "$root" && MANPATH=$root/usr/share/man systemd-analyze verify --root="$root" "$@" 2>&1)
      }
      out=$(verify /lib/systemd/system/floorcast.service /lib/systemd/system/lidar-bridge.service || echo "exit status $?")
      echo "$out"
      check "systemd-analyze verify accepts floorcast.service and lidar-bridge.service" [ -z "$out" ]
      sed 's/^Restart=on-failure/Restart=sometimes/' "$unit" > "$root/lib/systemd/system/broken.service"
      check "... and would say so of a unit with a mistake" bash -c "[ -n \"\$(cd '$root' && systemd-analyze verify --root='$root' --man=no /lib/systemd/system/broken.service 2>&1)\" ]"
      rm "$root/lib/systemd/system/broken.service"
    fi

    # The udev rules: udevadm verify where it exists (systemd 253), else the syntax check.
    rules=$root/lib/udev/rules.d/60-floorcast.rules
    if command -v udevadm > /dev/null && udevadm verify --help > /dev/null 2>&1; then
      check "udevadm verify accepts the rules" udevadm verify --resolve-names=never "$rules"
    else
      echo "note - udevadm verify is not available (systemd < 253): the syntax check instead"
      check "the udev rules pass the syntax check" python3 "$repo/tests/package/check_udev_rules.py" "$rules"
      sed 's/ATTRS{idVendor}==/ATTRS{idVendor}=/' "$rules" > "$work/broken.rules"
      check "... which would catch a broken rule" bash -c "! python3 '$repo/tests/package/check_udev_rules.py' '$work/broken.rules' > /dev/null"
    fi
    check "the udev rules name /dev/roomba (FT231X 0403:6015) and /dev/rplidar (CP2102 10c4:ea60)" \
      bash -c "grep -q 'ATTRS{idVendor}==\"0403\", ATTRS{idProduct}==\"6015\", SYMLINK+=\"roomba\"' '$rules' && grep -q 'ATTRS{idVendor}==\"10c4\", ATTRS{idProduct}==\"ea60\", SYMLINK+=\"rplidar\"' '$rules'"

    # Purge: the package's files, its state directory and its conffiles go.
    mkdir -p "$root/var/lib/floorcast/bundles/x" && : > "$root/var/lib/floorcast/state.txt"
    check "dpkg --purge removes both packages" dpkg --root="$root" --force-script-chrootless --purge floorcast-runtime floorcast-tools > "$work/dpkg.log" 2>&1
    check "... their programs, units and conffiles" test ! -e "$root/usr/bin/floorcast" -a ! -e "$root/lib/systemd/system/floorcast.service" -a ! -e "$root/etc/floorcast/robot.yaml"
    check "... and /var/lib/floorcast" test ! -e "$root/var/lib/floorcast"
    rm -rf "$root"
    ;;

  deploy)
    need_packages
    need_root
    # A bundle made by hand (the pipeline tests cover make bundle): the installed floorcast
    # checks it on arrival, and robot.yaml points at its `current` link.
    b=$work/floorcast-bundle-$version
    rm -rf "$b" "$work/robot"
    mkdir -p "$b/bin" "$b/data"
    cp "$build/runtime/app/floorcast" "$b/bin/floorcast"
    cp "$repo/scripts/verify-bundle.sh" "$b/bin/verify-bundle.sh"
    printf 'name: test\nmodules: []\n' > "$b/data/building.yaml"
    echo "floorcast bundle $version (package_test.sh)" > "$b/BUNDLE.txt"
    (cd "$b" && find . -type f | sed 's|^\./||' | sort | xargs -d '\n' sha256sum) > "$work/manifest"
    mv "$work/manifest" "$b/MANIFEST.sha256"
    status=0
    make -C "$repo" --no-print-directory -f pipeline/floors.mk deploy-run DIST="$work" VERSION="$version" \
      DEPLOY_DEBS="$runtime" ROBOT_ROOT="$work/robot" > "$work/out" 2>&1 || status=$?
    cat "$work/out"
    check "make deploy ROBOT_ROOT=DIR succeeds" [ "$status" -eq 0 ]
    check "... installs the runtime package there" test -x "$work/robot/usr/bin/floorcast" -a -f "$work/robot/etc/floorcast/robot.yaml"
    check "... with its user" grep -q '^floorcast:' "$work/robot/etc/passwd"
    check "... puts the bundle under /var/lib/floorcast/bundles with current" \
      [ "$(readlink "$work/robot/var/lib/floorcast/bundles/current")" = "floorcast-bundle-$version" ]
    check "... which verified on arrival" grep -qF "verify-bundle: $work/robot/var/lib/floorcast/bundles/floorcast-bundle-$version.incoming: OK" "$work/out"
    check "... and the installed floorcast accepts robot.yaml" grep -qF "floorcast run --bundle /var/lib/floorcast/bundles/current" "$work/out"
    check "... saying nothing was started" grep -qF "no service manager in a root prefix" "$work/out"
    status=0
    make -C "$repo" --no-print-directory -f pipeline/floors.mk deploy-run DIST="$work" VERSION="$version" \
      DEPLOY_DEBS="$runtime" ROBOT_ROOT="$work/robot" > "$work/out" 2>&1 || status=$?
    check "a second deploy (an upgrade in place) succeeds too" [ "$status" -eq 0 ]
    echo "tampered" >> "$b/BUNDLE.txt"
    status=0
    make -C "$repo" --no-print-directory -f pipeline/floors.mk deploy-run DIST="$work" VERSION="$version" \
      DEPLOY_DEBS="$runtime" ROBOT_ROOT="$work/robot" > "$work/out" 2>&1 || status=$?
    check "a bundle that does not verify is refused before anything is copied" [ "$status" -ne 0 ]
    check "... saying so" grep -qF "does not verify" "$work/out"
    rm -rf "$work/robot" "$b"
    ;;

  deploy_host)
    need_packages
    need_root
    # make deploy ROBOT=user@host with the robot played by this machine: ssh and scp run here,
    # the user is not root (id -u says 1000) so everything privileged goes through sudo, and
    # apt-get installs into a root prefix. What is checked is what deploy.sh asks of the robot.
    fake=$work/fake-robot shims=$work/shims log=$work/robot.log
    rm -rf "$fake" "$shims" "$log"
    mkdir -p "$shims" "$fake/tmp"
    shim() { printf '#!/usr/bin/env bash\n%s\n' "$2" > "$shims/$1" && chmod +x "$shims/$1"; }
    shim ssh 'while [[ $1 == -* ]]; do shift 2; done; host=$1; shift; echo "ssh $host: $*" >> '"$log"'; exec bash -c "$*"'
    shim scp 'args=(); for a in "$@"; do case $a in -q) ;; -o|BatchMode=yes) ;; *) args+=("$a") ;; esac; done
dest=${args[-1]#*:}; unset "args[-1]"; echo "scp ${args[*]##*/} -> $dest" >> '"$log"'; cp "${args[@]}" "$dest/"'
    shim id '[ "${1:-}" = -u ] && { echo 1000; exit 0; }; exec /usr/bin/id "$@"'
    shim sudo '[ "$1" = -n ] || { echo "sudo without -n" >> '"$log"'; exit 1; }; shift; echo "sudo $*" >> '"$log"'; exec "$@"'
    shim apt-get 'echo "apt-get $*" >> '"$log"'; [ "$1" = install ] || exit 0; debs=(); for a in "$@"; do [[ $a == *.deb ]] && debs+=("$a"); done
mkdir -p '"$fake"'/var/lib/dpkg/info '"$fake"'/var/lib/dpkg/updates; touch '"$fake"'/var/lib/dpkg/status
dpkg --root='"$fake"' --force-script-chrootless --force-depends -i "${debs[@]}" > /dev/null 2>&1'
    shim systemctl 'echo "systemctl $*" >> '"$log"
    shim journalctl 'echo "journalctl $*" >> '"$log"
    # Its own bundle directory: package.deploy may run beside it.
    b=$work/host/floorcast-bundle-$version
    rm -rf "$b"
    mkdir -p "$b/bin" "$b/data"
    cp "$build/runtime/app/floorcast" "$b/bin/floorcast"
    cp "$repo/scripts/verify-bundle.sh" "$b/bin/verify-bundle.sh"
    printf 'name: test\nmodules: []\n' > "$b/data/building.yaml"
    echo "floorcast bundle $version (package_test.sh)" > "$b/BUNDLE.txt"
    (cd "$b" && find . -type f | sed 's|^\./||' | sort | xargs -d '\n' sha256sum) > "$work/manifest-host"
    mv "$work/manifest-host" "$b/MANIFEST.sha256"
    status=0
    PATH=$shims:$PATH TMPDIR=$fake/tmp FLOORCAST_DEPLOY_BUNDLES=$fake/var/lib/floorcast/bundles \
      "$repo/scripts/deploy.sh" --package "$runtime" "$b" robot@roomba.test > "$work/out-host" 2>&1 || status=$?
    cat "$work/out-host" "$log"
    check "make deploy ROBOT=user@host succeeds" [ "$status" -eq 0 ]
    check "... copies the package to the robot" grep -q "^scp $(basename "$runtime") -> /tmp/floorcast-deploy\." "$log"
    check "... installs it with apt-get, as root through sudo -n" grep -q "^sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y /tmp/floorcast-deploy\..*/$(basename "$runtime")" "$log"
    check "... which installed it" test -x "$fake/usr/bin/floorcast"
    check "... rsyncs the bundle as root" grep -q "^sudo rsync --server" "$log"
    check "... into the robot's bundles, current switched" [ "$(readlink "$fake/var/lib/floorcast/bundles/current")" = "floorcast-bundle-$version" ]
    check "... verified there" grep -qF "verify-bundle: $fake/var/lib/floorcast/bundles/floorcast-bundle-$version.incoming: OK" "$work/out-host"
    check "... then enables and restarts floorcast.service, in that order" \
      bash -c "grep -n '^systemctl ' '$log' | cut -d: -f2- | tr '\n' ';' | grep -qx 'systemctl enable --quiet floorcast.service;systemctl restart floorcast.service;systemctl is-active --quiet floorcast.service;'"
    check "... and says so" grep -qF "deploy: floorcast.service restarted on robot@roomba.test" "$work/out-host"
    check "nothing privileged ran without sudo -n" bash -c "! grep -q 'sudo without -n' '$log'"
    # A service that does not stay up: deploy shows its journal and fails.
    shim systemctl 'echo "systemctl $*" >> '"$log"'; [ "$1" != is-active ]'
    status=0
    PATH=$shims:$PATH TMPDIR=$fake/tmp FLOORCAST_DEPLOY_BUNDLES=$fake/var/lib/floorcast/bundles \
      "$repo/scripts/deploy.sh" --package "$runtime" "$b" robot@roomba.test > "$work/out-host" 2>&1 || status=$?
    check "a service that is not running after the restart fails the deploy" [ "$status" -ne 0 ]
    check "... showing its journal" grep -q "^journalctl -u floorcast.service -n 15 --no-pager" "$log"
    check "... and saying where to look" grep -qF "floorcast.service is not running on robot@roomba.test" "$work/out-host"
    rm -rf "$fake" "$shims" "$work/host"
    ;;

  *)
    echo "package_test.sh: unknown step $step" >&2
    exit 2
    ;;
esac
finish
