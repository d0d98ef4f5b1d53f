# Shared helpers of the pipeline tests (sourced).
set -euo pipefail
# ctest may run under `make test`: keep the outer make's jobserver out of the inner makes.
unset MAKEFLAGS MFLAGS MAKELEVEL MAKEOVERRIDES || true
work=$(mktemp -d "${TMPDIR:-/tmp}/floorcast-pipeline-XXXXXX")
trap 'rm -rf "$work"' EXIT
. "$(dirname "${BASH_SOURCE[0]}")/../check.sh"
contains() { grep -qF -- "$2" "$1"; }
lacks() { ! grep -qF -- "$2" "$1"; }
count_lines() { grep -cF -- "$2" "$1" || true; }
