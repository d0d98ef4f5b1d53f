# Shared helpers of the pipeline tests (sourced).
set -euo pipefail
# ctest may run under `make test`: keep the outer make's jobserver out of the inner makes.
unset MAKEFLAGS MFLAGS MAKELEVEL MAKEOVERRIDES || true
work=$(mktemp -d "${TMPDIR:-/tmp}/floorcast-pipeline-XXXXXX")
trap 'rm -rf "$work"' EXIT
fails=0
check() {  # check DESCRIPTION COMMAND...
  local what=$1
  shift
  if "$@"; then echo "ok   - $what"; else echo "FAIL - $what"; fails=$((fails + 1)); fi
}
finish() {
  if [ "$fails" -ne 0 ]; then echo "$fails check(s) failed"; exit 1; fi
  echo "all checks passed"
}
contains() { grep -qF -- "$2" "$1"; }
lacks() { ! grep -qF -- "$2" "$1"; }
count_lines() { grep -cF -- "$2" "$1" || true; }
