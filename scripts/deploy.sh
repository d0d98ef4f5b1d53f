#!/usr/bin/env bash
# deploy.sh BUNDLE_DIR ROBOT — copies a bundle to the robot and verifies it there
# (docs/deployment.md), run by `make deploy ROBOT=...`.
#   ROBOT=user@host:/path   rsync over ssh, verification run on the robot
#   ROBOT=/some/dir         a local directory (how the tests deploy)
# The bundle lands in ROBOT/NAME.incoming (unchanged files hard-linked from the current bundle,
# so only what changed travels), is verified there with its own bin/verify-bundle.sh, and only
# then becomes ROBOT/NAME with ROBOT/current pointing at it. A bundle that fails verification
# is left in NAME.incoming and `current` is untouched.
set -euo pipefail
die() { echo "deploy: $*" >&2; exit 1; }
[ $# -eq 2 ] || die "usage: deploy.sh BUNDLE_DIR user@host:/path|DIR"
bundle=${1%/} robot=$2
[ -f "$bundle/MANIFEST.sha256" ] || die "$bundle is not a bundle (no MANIFEST.sha256): run make bundle"
"$bundle/bin/verify-bundle.sh" "$bundle" > /dev/null || die "the local bundle $bundle does not verify; rebuild it (make bundle)"
name=$(basename "$bundle")

if [[ $robot =~ ^[^/]+: ]]; then
  host=${robot%%:*} path=${robot#*:}
  [ -n "$path" ] || die "ROBOT=$robot has no path after the colon"
  run() { ssh -o BatchMode=yes "$host" "$1"; }
  dest="$host:$path"
  rsh=(-e "ssh -o BatchMode=yes")
else
  path=$robot
  run() { bash -c "$1"; }
  dest=$path
  rsh=()
fi
q() { printf '%q' "$1"; }
run "mkdir -p $(q "$path")" || die "cannot create $robot"
link=()
if run "test -d $(q "$path/current")"; then link=(--link-dest="$path/current/"); fi
echo "deploy: copying $name to $robot"
rsync -a --delete "${rsh[@]}" "${link[@]}" "$bundle/" "$dest/$name.incoming/" || die "rsync to $robot failed"
verify() { run "bash $(q "$path/$name.incoming/bin/verify-bundle.sh") $(q "$path/$name.incoming")"; }
if ! verify; then
  # rsync's quick check (size and time) may have linked a damaged file from the current bundle,
  # or a transfer went wrong: copy again comparing contents, without links, and re-verify.
  echo "deploy: verification failed on arrival; copying again with checksums" >&2
  rsync -a --delete --checksum "${rsh[@]}" "$bundle/" "$dest/$name.incoming/" || die "rsync to $robot failed"
  verify || die "the bundle does not verify on arrival; left in $robot/$name.incoming, current unchanged"
fi
run "cd $(q "$path") && rm -rf $(q "$name") && mv $(q "$name.incoming") $(q "$name") && ln -sfn $(q "$name") current" \
  || die "could not switch $robot/current to $name"
echo "deploy: $robot/$name verified; $robot/current -> $name"
