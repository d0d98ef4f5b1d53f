#!/usr/bin/env bash
# deploy.sh [--package DEB]... BUNDLE_DIR ROBOT — copies a bundle to the robot and verifies it
# there (docs/deployment.md), run by `make deploy ROBOT=...` (or ROBOT_ROOT=...).
# Without --package, only the bundle:
#   ROBOT=user@host:/path   rsync over ssh, verification run on the robot
#   ROBOT=/some/dir         a local directory (how the tests deploy)
# The bundle lands in ROBOT/NAME.incoming (unchanged files hard-linked from the current bundle,
# so only what changed travels), is verified there with its own bin/verify-bundle.sh, and only
# then becomes ROBOT/NAME with ROBOT/current pointing at it. A bundle that fails verification
# is left in NAME.incoming and `current` is untouched.
# With --package (the Debian way, issue 17), ROBOT is a machine, not a directory:
#   ROBOT=user@host         the packages are copied and installed with apt-get (which brings
#                           their dependencies), the bundle goes to /var/lib/floorcast/bundles as
#                           above, then floorcast.service is enabled and restarted and must be
#                           running 3 s later (else its journal is shown); sudo -n when the user
#                           is not root
#   ROBOT=/some/dir         a root prefix (the tests): dpkg --root DIR installs the packages (the
#                           maintainer scripts make the user and directories inside DIR), the
#                           bundle goes to DIR/var/lib/floorcast/bundles, and the installed
#                           floorcast checks robot.yaml and the bundle; nothing is started
set -euo pipefail
die() { echo "deploy: $*" >&2; exit 1; }
packages=()
while [ $# -gt 0 ] && [ "$1" = --package ]; do
  [ $# -ge 2 ] && [ -f "$2" ] || die "--package ${2:-}: no such file (run make package)"
  packages+=("$2")
  shift 2
done
[ $# -eq 2 ] || die "usage: deploy.sh [--package DEB]... BUNDLE_DIR user@host:/path|DIR (with --package: user@host|DIR)"
bundle=${1%/} robot=$2
[ -f "$bundle/MANIFEST.sha256" ] || die "$bundle is not a bundle (no MANIFEST.sha256): run make bundle"
"$bundle/bin/verify-bundle.sh" "$bundle" > /dev/null || die "the local bundle $bundle does not verify; rebuild it (make bundle)"
name=$(basename "$bundle")
q() { printf '%q' "$1"; }
priv=        # the command prefix for what needs root on the robot
rsync_path=()

# ---- where to -------------------------------------------------------------------------------
# Where the robot keeps its bundles (robot.yaml's default names .../current). Overridable only
# for the test that plays the robot on this machine (tests/package, deploy_host).
bundles=${FLOORCAST_DEPLOY_BUNDLES:-/var/lib/floorcast/bundles}
if [ ${#packages[@]} -gt 0 ]; then
  case $robot in
    /*) mode=root root=${robot%/} path=${robot%/}$bundles ;;
    *:* | */*) die "with packages ROBOT is user@host or a local root directory, not $robot" ;;
    *) mode=host host=$robot path=$bundles ;;
  esac
elif [[ $robot =~ ^[^/]+: ]]; then
  mode=path host=${robot%%:*} path=${robot#*:}
  [ -n "$path" ] || die "ROBOT=$robot has no path after the colon"
else
  mode=local path=$robot
fi
if [ -n "${host:-}" ]; then
  run() { ssh -o BatchMode=yes "$host" "$1"; }
  dest="$host:$path"
  rsh=(-e "ssh -o BatchMode=yes")
else
  run() { bash -c "$1"; }
  dest=$path
  rsh=()
fi

# ---- the packages ---------------------------------------------------------------------------
if [ "$mode" = host ]; then
  uid=$(run 'id -u') || die "cannot reach $host over ssh (set up a key: BatchMode, no password prompts)"
  if [ "$uid" != 0 ]; then priv='sudo -n ' rsync_path=(--rsync-path="sudo -n rsync"); fi
  tmp=$(run 'mktemp -d /tmp/floorcast-deploy.XXXXXX') || die "cannot make a directory on $host"
  echo "deploy: copying ${packages[*]##*/} to $host"
  scp -q -o BatchMode=yes "${packages[@]}" "$host:$tmp/" || die "scp to $host failed"
  debs=$(for p in "${packages[@]}"; do printf '%q ' "$tmp/${p##*/}"; done)
  # apt-get installs ./*.deb with their dependencies (and Recommends: rsync, the cue players);
  # when its package lists are stale it is run again after an update.
  install="${priv}env DEBIAN_FRONTEND=noninteractive apt-get install -y $debs"
  run "$install || { ${priv}apt-get update -q && $install; }" || die "installing the packages on $host failed (above)"
  run "rm -rf $(q "$tmp")" || true
elif [ "$mode" = root ]; then
  [ "$(id -u)" = 0 ] || die "installing into the root prefix $root needs root (dpkg --root, chown)"
  mkdir -p "$root/var/lib/dpkg/info" "$root/var/lib/dpkg/updates"
  [ -f "$root/var/lib/dpkg/status" ] || : > "$root/var/lib/dpkg/status"
  echo "deploy: installing ${packages[*]##*/} into the root prefix $root"
  # The prefix has no dpkg database of its dependencies (they are this machine's); the
  # maintainer scripts run here, with DPKG_ROOT=$root (docs/deployment.md).
  dpkg --root="$root" --force-script-chrootless --force-depends -i "${packages[@]}" \
    > "$root/.deploy-dpkg.log" 2>&1 || { cat "$root/.deploy-dpkg.log" >&2; die "dpkg --root $root failed"; }
fi

# ---- the bundle -----------------------------------------------------------------------------
run "${priv}mkdir -p $(q "$path")" || die "cannot create $path on ${host:-this machine}"
link=()
if run "test -d $(q "$path/current")"; then link=(--link-dest="$path/current/"); fi
echo "deploy: copying $name to $dest"
rsync -a --delete "${rsh[@]}" "${rsync_path[@]}" "${link[@]}" "$bundle/" "$dest/$name.incoming/" || die "rsync to $dest failed"
verify() { run "bash $(q "$path/$name.incoming/bin/verify-bundle.sh") $(q "$path/$name.incoming")"; }
if ! verify; then
  # rsync's quick check (size and time) may have linked a damaged file from the current bundle,
  # or a transfer went wrong: copy again comparing contents, without links, and re-verify.
  echo "deploy: verification failed on arrival; copying again with checksums" >&2
  rsync -a --delete --checksum "${rsh[@]}" "${rsync_path[@]}" "$bundle/" "$dest/$name.incoming/" || die "rsync to $dest failed"
  verify || die "the bundle does not verify on arrival; left in $dest/$name.incoming, current unchanged"
fi
run "cd $(q "$path") && ${priv}rm -rf $(q "$name") && ${priv}mv $(q "$name.incoming") $(q "$name") && ${priv}ln -sfn $(q "$name") current" \
  || die "could not switch $dest/current to $name"
echo "deploy: $dest/$name verified; $dest/current -> $name"

# ---- the service ----------------------------------------------------------------------------
if [ "$mode" = host ]; then
  run "${priv}systemctl enable --quiet floorcast.service && ${priv}systemctl restart floorcast.service" ||
    die "could not restart floorcast.service on $host"
  sleep 3
  if ! run "systemctl is-active --quiet floorcast.service"; then
    run "${priv}journalctl -u floorcast.service -n 15 --no-pager" >&2 || true
    die "floorcast.service is not running on $host (its journal above; robot.yaml: /etc/floorcast/robot.yaml)"
  fi
  echo "deploy: floorcast.service restarted on $host with $name"
elif [ "$mode" = root ]; then
  # No service manager runs in a root prefix: check what the service would run instead.
  "$root/usr/bin/floorcast" --version > /dev/null || die "the installed floorcast does not run"
  "$root/usr/bin/floorcast" verify-bundle "$path/current" ||
    die "the installed floorcast refuses the bundle $path/current"
  "$root/usr/bin/floorcast" service --config "$root/etc/floorcast/robot.yaml" --dry-run ||
    die "$root/etc/floorcast/robot.yaml is refused"
  echo "deploy: $root: packages installed, bundle current; no service manager in a root prefix, nothing started"
fi
