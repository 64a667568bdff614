# Sourced by the bad-input CLI tests (not a test itself). Needs $T (the test's scratch folder) and
# sets fail=1 on a failing case.
# check <name> <expected-substring> <command...>: the command must exit 2 with ONE error line of at
# most 300 characters holding the substring, and leave nothing at $T/out_<name>.
check() {
  local name=$1 expect=$2
  shift 2
  local err rc lines
  err=$("$@" 2>&1 >/dev/null)
  rc=$?
  lines=$(printf '%s\n' "$err" | grep -c .)
  if [ "$rc" -ne 2 ]; then echo "FAIL $name: exit code $rc, expected 2 ($err)"; fail=1; return; fi
  if [ "$lines" -ne 1 ]; then echo "FAIL $name: expected one line of error, got $lines: ${err:0:600}"; fail=1; return; fi
  if [ "${#err}" -gt 300 ]; then echo "FAIL $name: error line has ${#err} characters"; fail=1; return; fi
  if ! printf '%s' "$err" | grep -qF -- "$expect"; then echo "FAIL $name: error '$err' lacks '$expect'"; fail=1; return; fi
  if [ -e "$T/out_$name" ]; then echo "FAIL $name: output left in $T/out_$name"; fail=1; return; fi
  echo "ok   $name: $err"
}
