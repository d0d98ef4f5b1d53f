# The TAP-like checks of the shell tests (sourced by tests/pipeline/lib.sh, tests/package/...):
# check DESCRIPTION COMMAND... prints ok/FAIL and counts failures; finish exits 1 after any.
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
