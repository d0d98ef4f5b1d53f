#!/usr/bin/env bash
# verify-bundle.sh DIR — checks a floorcast bundle against its MANIFEST.sha256 (docs/deployment.md).
# Ships inside every bundle as bin/verify-bundle.sh, so the robot can check what it received with
# nothing but bash and coreutils. Exit 0 when every file listed is present and matches its
# SHA-256, nothing unlisted is present, the manifest is well-formed, and the runtime's shared
# libraries resolve on this machine; otherwise exit 1 naming the first problem per kind.
set -u
export LC_ALL=C
fail() { echo "verify-bundle: $dir: $*" >&2; exit 1; }
[ $# -eq 1 ] || { echo "usage: verify-bundle.sh BUNDLE_DIR" >&2; exit 2; }
dir=${1%/}
[ -d "$dir" ] || fail "not a directory"
manifest=$dir/MANIFEST.sha256
[ -f "$manifest" ] || fail "MANIFEST.sha256 is missing"

# Every line: 64 lower-case hex digits, two spaces, a relative path without '..' or '//'.
bad=$(grep -nvE '^[0-9a-f]{64}  [A-Za-z0-9._+-][A-Za-z0-9._+/-]*$' "$manifest" | head -n 1)
[ -z "$bad" ] || fail "MANIFEST.sha256 line ${bad%%:*} is malformed: ${bad#*:}"
bad=$(cut -c67- "$manifest" | grep -nE '(^|/)\.\.?(/|$)|//|/$' | head -n 1)
[ -z "$bad" ] || fail "MANIFEST.sha256 line ${bad%%:*} names a path outside the bundle: ${bad#*:}"
dup=$(cut -c67- "$manifest" | sort | uniq -d | head -n 1)
[ -z "$dup" ] || fail "MANIFEST.sha256 lists $dup twice"
for required in bin/floorcast data/building.yaml BUNDLE.txt; do
  grep -qxF "$required" <(cut -c67- "$manifest") || fail "MANIFEST.sha256 does not list $required"
done

# Nothing but regular files and directories; nothing unlisted.
odd=$(cd "$dir" && find . -mindepth 1 ! -type f ! -type d | sed 's|^\./||' | head -n 1)
[ -z "$odd" ] || fail "$odd is not a regular file (links and devices are refused)"
extra=$(comm -23 <(cd "$dir" && find . -type f ! -path ./MANIFEST.sha256 | sed 's|^\./||' | sort) \
                 <(cut -c67- "$manifest" | sort) | head -n 1)
[ -z "$extra" ] || fail "$extra is not in MANIFEST.sha256 (unexpected file)"

# The sums. sha256sum reports "path: FAILED" or "path: FAILED open or read".
report=$(cd "$dir" && sha256sum --check --strict MANIFEST.sha256 2>&1 | grep -v ': OK$')
if [ -n "$report" ]; then
  first=$(printf '%s\n' "$report" | grep -m1 'FAILED')
  path=${first%%: FAILED*}
  count=$(printf '%s\n' "$report" | grep -c 'FAILED')
  if [ -e "$dir/$path" ]; then
    fail "$path does not match MANIFEST.sha256 (modified or corrupt; $count file(s) failed)"
  else
    fail "$path is missing ($count file(s) failed)"
  fi
fi

# The runtime's shared libraries must resolve here (a static binary has none).
if command -v ldd > /dev/null && ldd "$dir/bin/floorcast" > /dev/null 2>&1; then
  missing=$(ldd "$dir/bin/floorcast" | grep 'not found' | awk '{print $1}' | tr '\n' ' ')
  [ -z "$missing" ] || fail "bin/floorcast needs shared libraries not found on this machine: $missing(see BUNDLE.txt)"
fi

files=$(wc -l < "$manifest")
size=$(du -sh "$dir/." | cut -f1)
echo "verify-bundle: $dir: OK ($files files, $size)"
