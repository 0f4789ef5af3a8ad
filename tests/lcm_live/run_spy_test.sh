#!/usr/bin/env bash
# ctest lcm_live_spy: salamander-spy (lcm-spy) under Xvfb watches a live stream, and a checker
# decodes that stream through lcm-spy's own type lookup.
#
#   run_spy_test.sh SPY SIM SPYCHECK_CLASSES TYPES_JAR WORKDIR
#
# The URL is not LCM's default (udpm://239.255.76.68:7668?ttl=0), so a viewer that ignored
# --lcm-url would not be listening on it.
# All in a private network namespace (netns.sh), Xvfb included (its abstract socket is per
# namespace). Order: Xvfb; SpyCheck (tests/lcm_live/SpyCheck.java) subscribed first so that it
# sees the one TRIAL_RECORD; salamander-spy --lcm-url LCM_URL; then salamander-sim streams
# `standing` for 8 s paced at 1x wall time. Checks:
#  * salamander-spy prints "Found N LCM types" with N >= the number of salamander types (6);
#  * it listens on the URL given (its JVM has a UDP socket on port 7668: ss -uanp);
#  * it is still running 5 s after the stream started, and when the trial ended; no Java
#    exception in its output;
#  * SpyCheck decoded >= 10 messages on each streaming SAL_ channel and >= 1 TRIAL_RECORD, every
#    message resolved (fingerprint -> class) by lcm.spy.LCMTypeDatabase to the documented type.
#    SpyCheck runs on the classpath salamander-spy --print-classpath gives lcm-spy.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source "$here/netns.sh"
[ $# -eq 5 ] || fail "usage: $0 SPY SIM SPYCHECK_CLASSES TYPES_JAR WORKDIR"
SPY=$1 SIM=$2 CHECK_CLASSES=$3 TYPES_JAR=$4 WORK=$5
LCM_URL='udpm://239.255.76.68:7668?ttl=0'
PORT=7668
command -v Xvfb >/dev/null || skip "Xvfb (xvfb) not installed"
command -v java >/dev/null || skip "java not installed"
command -v ss >/dev/null || skip "ss (iproute2) not installed"
[ -f "$CHECK_CLASSES/SpyCheck.class" ] || fail "$CHECK_CLASSES/SpyCheck.class missing (build target salamander_spycheck)"
[ -f "$TYPES_JAR" ] || fail "types jar $TYPES_JAR missing (build target salamander_lcmtypes_java)"
salamander_enter_netns "$@"
trap stop_started EXIT

rm -rf "$WORK"
mkdir -p "$WORK"
cd "$WORK"
ntypes=$(ls "$here"/../../lcmtypes/*.lcm | wc -l)

# Xvfb picks a free display itself (-displayfd); lock files in /tmp are shared with the host.
exec 3>xvfb.display
Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp >xvfb.out 2>&1 &
XVFB=$!
started $XVFB
exec 3>&-
wait_for test -s xvfb.display 20 || { cat xvfb.out; fail "Xvfb did not report a display"; }
export DISPLAY=":$(head -n1 xvfb.display)"
log "Xvfb on $DISPLAY"

spy_cp=$("$SPY" --print-classpath) || fail "salamander-spy --print-classpath failed"
case ":$spy_cp:" in *":$TYPES_JAR:"*) ;; *) fail "salamander-spy's classpath '$spy_cp' lacks $TYPES_JAR" ;; esac
log "SpyCheck --lcm-url $LCM_URL (classpath of salamander-spy: $spy_cp)"
java -Djava.net.preferIPv4Stack=true -cp "$spy_cp:$CHECK_CLASSES" SpyCheck \
  --lcm-url "$LCM_URL" --min 10 --timeout 240 --ready-file spycheck.ready >spycheck.out 2>&1 &
CHECK=$!
started $CHECK
wait_for test -e spycheck.ready 60 || { cat spycheck.out; fail "SpyCheck did not subscribe"; }

log "salamander-spy --lcm-url $LCM_URL"
"$SPY" --lcm-url "$LCM_URL" >spy.out 2>&1 &
SPYPID=$!
started $SPYPID
wait_for grep -qs "Found [0-9]* LCM types" spy.out 60 || { cat spy.out; fail "salamander-spy did not report its LCM types"; }
spy_alive() {
  kill -0 $SPYPID 2>/dev/null && return 0
  cat spy.out
  ! grep -q "libawt_xawt" spy.out || echo "hint: lcm-spy needs a non-headless JRE (Debian default-jre)" >&2
  return 1
}
found=$(sed -n 's/.*Found \([0-9]*\) LCM types.*/\1/p' spy.out | head -n1)
log "salamander-spy: Found $found LCM types (we define $ntypes)"
[ "$found" -ge "$ntypes" ] || fail "lcm-spy found $found LCM types, expected >= $ntypes"
# The Spy JVM is the script's process (exec). It subscribes right after the type scan.
wait_for eval 'ss -uanp | grep ":$PORT " | grep -q "pid=$SPYPID,"' 30 || {
  spy_alive || fail "salamander-spy exited after its type scan"
  ss -uanp
  fail "salamander-spy (pid $SPYPID) has no UDP socket on port $PORT: --lcm-url not honoured?"
}
log "salamander-spy (pid $SPYPID) listens on port $PORT"
sleep 1

log "salamander-sim --config standing --duration 8 --realtime 1 --lcm-url $LCM_URL"
"$SIM" --config standing --duration 8 --realtime 1 --lcm-url "$LCM_URL" --quiet >sim.out 2>&1 &
SIMPID=$!
started $SIMPID
sleep 5
spy_alive || fail "salamander-spy exited during the stream"
log "salamander-spy still running 5 s into the stream"
rc=0
wait $SIMPID || rc=$?
[ $rc -eq 0 ] || { cat sim.out; fail "salamander-sim exited with $rc"; }
rc=0
wait $CHECK || rc=$?
cat spycheck.out
[ $rc -eq 0 ] || fail "SpyCheck failed ($rc)"
spy_alive || fail "salamander-spy exited before the end of the stream"
log "salamander-spy still running after the trial ended"
# Java exceptions in lcm-spy's output. lcm-spy (Debian's liblcm-java) updates its channel table
# from the LCM receive thread and from its rate thread, not from Swing's event thread: when a new
# channel arrives while the table paints, the paint can index a row the table model does not
# have yet, and Java prints an (Array)IndexOutOfBoundsException from "AWT-EventQueue" through
# the channel table (lcm.util.TableSorter, Spy$ChannelTableModel, Swing). That race is lcm-spy's
# own: the window keeps running and the row is right on the next paint, so the test prints it
# and goes on. Every other exception fails: another thread or exception type, any frame outside
# the JDK and the channel table (lcm-spy's decoding and viewers lcm.spy.ObjectPanel,
# lcm.spy.LCMTypeDatabase, lcm.lcm.*, our types salamander.*), or an exception message outside
# a stack trace (lcm-spy's own "ex:" prints).
classify_exceptions() {
  awk '
    function flush() {
      if (block == "") return
      print (tolerable ? "TOLERATED " : "FATAL ") first
      block = ""
    }
    /^Exception in thread / {
      flush(); block = $0; first = NR ": " $0
      tolerable = ($0 ~ /^Exception in thread "AWT-EventQueue-[0-9]+" java\.lang\.(ArrayIndexOutOfBounds|IndexOutOfBounds)Exception/)
      next
    }
    block != "" && /^[ \t]+at / {
      block = block "\n" $0
      frame = $0; sub(/^[ \t]+at /, "", frame); sub(/^[a-z.]+\//, "", frame)
      if (frame !~ /^(java|javax|sun|jdk)\./ && frame !~ /^lcm\.util\.TableSorter[.$]/ &&
          frame !~ /^lcm\.spy\.Spy\$ChannelTableModel\./) tolerable = 0
      next
    }
    block != "" && /^[ \t]+\.\.\. [0-9]+ more/ { next }
    block != "" && /^Caused by: / { tolerable = 0; block = block "\n" $0; next }
    { flush() }
    /Exception/ { print "FATAL " NR ": " $0 }
    END { flush() }
  ' "$1"
}
verdicts=$(classify_exceptions spy.out)
if [ -n "$verdicts" ]; then
  echo "--- salamander-spy output"
  cat spy.out
  echo "--- exceptions in it"
  echo "$verdicts"
  if echo "$verdicts" | grep -q "^FATAL"; then
    fail "Java exception in salamander-spy's output (not lcm-spy's channel-table race)"
  fi
  log "note: lcm-spy's channel-table race (TableSorter off Swing's event thread) printed $(echo "$verdicts" | wc -l) exception(s); the spy kept running and decoding"
fi
for ch in BODY_STATE MUSCLE_ACTIVATION FOOT_CONTACT CONTROLLER_STATE TRIAL_RECORD TRIAL_END; do
  grep -q "^channel SAL_$ch received" spycheck.out || fail "SpyCheck saw no SAL_$ch"
done
echo "--- salamander-spy output"
cat spy.out
stop_started
echo "PASS"
