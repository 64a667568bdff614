# Helpers of the SIGKILL checks (tests/cli/sigkill_outputs.sh, scripts/sigkill_sweep.sh).
# kill_after SECONDS CMD...: starts CMD, SIGKILLs it after SECONDS (if still running).
kill_after() {
  local s=$1; shift
  "$@" > /dev/null 2>&1 &
  local pid=$!
  sleep "$s"
  kill -9 "$pid" 2> /dev/null
  wait "$pid" 2> /dev/null
}
# duration CMD...: runs CMD and prints its wall time [s].
duration() { local t0 t1; t0=$(date +%s.%N); "$@" > /dev/null 2>&1; t1=$(date +%s.%N); /usr/bin/python3 -c "print($t1-$t0)"; }
