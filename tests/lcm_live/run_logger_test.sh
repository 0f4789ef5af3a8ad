#!/usr/bin/env bash
# ctest lcm_live_logger: a live udpm:// stream recorded by the real lcm-logger equals the log the
# simulator writes itself.
#
#   run_logger_test.sh SIM ANALYZE LOG_INFO WORKDIR
#
# In a private network namespace (netns.sh): lcm-logger records LCM_URL while salamander-sim
# runs `standing` for 1 s paced at 2x wall time (--realtime 2, so nothing is dropped) and
# publishes there; the logger is stopped with SIGINT after the trial ended. Then the same trial
# writes --log DIRECT. Checks: per-channel message counts of both logs are equal (and as
# expected: 1 record, 1 end, one message per sample on each sample channel), the samples are
# bit-identical (log-info digest), and salamander-analyze gives identical JSON for both logs,
# which also equals the simulator's --summary-json apart from the wall-clock real-time factor.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source "$here/netns.sh"
[ $# -eq 4 ] || fail "usage: $0 SIM ANALYZE LOG_INFO WORKDIR"
SIM=$1 ANALYZE=$2 LOG_INFO=$3 WORK=$4
command -v lcm-logger >/dev/null || skip "lcm-logger (liblcm-bin) not installed"
salamander_enter_netns "$@"
trap stop_started EXIT

rm -rf "$WORK"
mkdir -p "$WORK"
cd "$WORK"
TRIAL=(--config standing --duration 1)

log "lcm-logger --lcm-url=$LCM_URL logger.lcmlog"
lcm-logger --lcm-url="$LCM_URL" -f logger.lcmlog >logger.out 2>&1 &
LOGGER=$!
started $LOGGER
# lcm-logger subscribes right after it opens the file; give it a moment beyond that.
wait_for grep -q "Opening log file" logger.out 10 || { cat logger.out; fail "lcm-logger did not start"; }
sleep 1
kill -0 $LOGGER 2>/dev/null || { cat logger.out; fail "lcm-logger exited"; }

log "salamander-sim ${TRIAL[*]} --realtime 2 --lcm-url $LCM_URL"
"$SIM" "${TRIAL[@]}" --realtime 2 --lcm-url "$LCM_URL" --summary-json live.json --quiet ||
  fail "salamander-sim (live) exited with $?"

# Stop the logger once its file has stopped growing (it flushes every 100 ms).
prev=-1
for _ in $(seq 100); do
  size=$(stat -c %s logger.lcmlog)
  [ "$size" = "$prev" ] && break
  prev=$size
  sleep 0.3
done
log "stopping lcm-logger (SIGINT); logger.lcmlog is $size bytes"
kill -INT $LOGGER
rc=0
wait $LOGGER || rc=$?
[ $rc -eq 0 ] || { cat logger.out; fail "lcm-logger exited with $rc after SIGINT"; }

log "salamander-sim ${TRIAL[*]} --log direct.lcmlog"
"$SIM" "${TRIAL[@]}" --log direct.lcmlog --summary-json direct.json --quiet ||
  fail "salamander-sim (direct) exited with $?"

"$LOG_INFO" logger.lcmlog >logger.info || fail "ReadLog(logger.lcmlog) failed"
"$LOG_INFO" direct.lcmlog >direct.info || fail "ReadLog(direct.lcmlog) failed"
echo "--- messages per channel:   lcm-logger   direct"
LC_ALL=C join <(awk '$1 == "channel" {print $2, $3}' logger.info) <(awk '$1 == "channel" {print $2, $3}' direct.info) -a1 -a2 -e - -o 0,1.2,2.2 |
  awk '{printf "    %-24s %10s %8s\n", $1, $2, $3}'
diff <(grep '^channel' logger.info) <(grep '^channel' direct.info) ||
  fail "per-channel message counts differ between lcm-logger's log and the direct log"

samples=$(awk '$1 == "samples" {print $2}' direct.info)
[ "$samples" -gt 100 ] || fail "direct log has only $samples samples"
for ch in BODY_STATE MUSCLE_ACTIVATION FOOT_CONTACT CONTROLLER_STATE; do
  n=$(awk -v c="SAL_$ch" '$1 == "channel" && $2 == c {print $3}' logger.info)
  [ "${n:-0}" = "$samples" ] || fail "SAL_$ch: $n messages, expected one per sample ($samples)"
done
for ch in TRIAL_RECORD TRIAL_END; do
  n=$(awk -v c="SAL_$ch" '$1 == "channel" && $2 == c {print $3}' logger.info)
  [ "${n:-0}" = 1 ] || fail "SAL_$ch: ${n:-0} messages in lcm-logger's log, expected 1"
done
others=$(awk '$1 == "channel" && $2 !~ /^SAL_/' logger.info)
[ -z "$others" ] || fail "unexpected channels in the namespace: $others"
diff <(grep -v '^channel' logger.info) <(grep -v '^channel' direct.info) ||
  fail "the samples read back differ (digest/last sample/end)"
log "samples: $samples in both logs; digest $(awk '$1 == "digest" {print $2}' direct.info) in both"

"$ANALYZE" logger.lcmlog --json analyze_logger.json >analyze_logger.txt || fail "salamander-analyze logger.lcmlog"
"$ANALYZE" direct.lcmlog --json analyze_direct.json >analyze_direct.txt || fail "salamander-analyze direct.lcmlog"
cmp analyze_logger.json analyze_direct.json || {
  diff analyze_logger.json analyze_direct.json
  fail "salamander-analyze JSON differs between the two logs"
}
log "salamander-analyze: identical JSON for both logs ($(wc -c <analyze_direct.json) bytes)"
# The simulator's own summary (same metrics code) agrees, but for the wall-clock factor.
for j in live.json direct.json; do
  diff <(grep -v real_time_factor analyze_direct.json) <(grep -v real_time_factor $j) ||
    fail "salamander-analyze JSON differs from the simulator's $j"
done
cat analyze_direct.json
echo "PASS"
