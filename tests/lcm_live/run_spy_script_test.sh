#!/usr/bin/env bash
# ctest lcm_spy_script: the salamander-spy script itself (no network, no display).
#
#   run_spy_script_test.sh SPY SPY_INSTALLED TYPES_JAR WORKDIR
#
# SPY is the build-tree copy, SPY_INSTALLED the copy `cmake --install` puts in bin/. Checks:
# --help; the types jar is found in the build tree, in an installed layout
# (<prefix>/share/java/salamander_lcmtypes.jar next to <prefix>/bin, also through a symlink),
# and from $SALAMANDER_LCMTYPES_JAR; a missing jar is a clear error; the installed copy holds no
# build-tree path; and the Java command line (seen through a stand-in JAVA) starts lcm.spy.Spy
# with the three jars and passes --lcm-url URL / -l URL / --lcm-url=URL and other options on.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source "$here/netns.sh"
[ $# -eq 4 ] || fail "usage: $0 SPY SPY_INSTALLED TYPES_JAR WORKDIR"
SPY=$1 SPY_INST=$2 TYPES_JAR=$3 WORK=$4
[ -f "$TYPES_JAR" ] || fail "types jar $TYPES_JAR missing (build target salamander_lcmtypes_java)"
rm -rf "$WORK"
mkdir -p "$WORK"
cd "$WORK"
unset SALAMANDER_LCMTYPES_JAR CLASSPATH JAVA

"$SPY" --help >help.txt || fail "--help exited with $?"
grep -q -- "--lcm-url" help.txt || fail "--help does not mention --lcm-url"
grep -q "salamander_lcmtypes.jar" help.txt || fail "--help does not say where the types jar is looked up"
log "--help ok"

cp=$("$SPY" --print-classpath) || fail "--print-classpath (build tree) failed"
case ":$cp:" in *":$TYPES_JAR:"*) ;; *) fail "build-tree copy: classpath '$cp' lacks $TYPES_JAR" ;; esac
case "$cp" in *lcm.jar*jchart2d.jar*) ;; *) fail "classpath '$cp' lacks lcm.jar / jchart2d.jar" ;; esac
log "build tree: $cp"

# An installed layout.
mkdir -p prefix/bin prefix/share/java elsewhere
cp "$SPY_INST" prefix/bin/salamander-spy
! grep -q "$(dirname "$TYPES_JAR")" prefix/bin/salamander-spy || fail "installed copy mentions the build tree"
rc=0
prefix/bin/salamander-spy --print-classpath >nojar.out 2>&1 || rc=$?
[ $rc -ne 0 ] && grep -q "salamander_lcmtypes.jar not found" nojar.out ||
  fail "installed copy without a jar: rc $rc, '$(cat nojar.out)'"
cp "$TYPES_JAR" prefix/share/java/salamander_lcmtypes.jar
want="$WORK/prefix/share/java/salamander_lcmtypes.jar"
cp=$(prefix/bin/salamander-spy --print-classpath) || fail "installed copy: --print-classpath failed"
case ":$cp:" in *":$want:"*) ;; *) fail "installed copy: classpath '$cp' lacks $want" ;; esac
ln -s "$WORK/prefix/bin/salamander-spy" elsewhere/spy
cp=$(elsewhere/spy --print-classpath) || fail "through a symlink: --print-classpath failed"
case ":$cp:" in *":$want:"*) ;; *) fail "through a symlink: classpath '$cp' lacks $want" ;; esac
log "installed: $cp"

# $SALAMANDER_LCMTYPES_JAR wins.
cp "$TYPES_JAR" own.jar
cp=$(SALAMANDER_LCMTYPES_JAR="$WORK/own.jar" "$SPY" --print-classpath) || fail "env var: --print-classpath failed"
case ":$cp:" in *":$WORK/own.jar:"*) ;; *) fail "SALAMANDER_LCMTYPES_JAR: classpath '$cp' lacks own.jar" ;; esac
rc=0
SALAMANDER_LCMTYPES_JAR="$WORK/none.jar" "$SPY" --print-classpath >bad.out 2>&1 || rc=$?
[ $rc -ne 0 ] && grep -q "none.jar" bad.out || fail "a missing SALAMANDER_LCMTYPES_JAR is not an error"
# $CLASSPATH (the user's own types) is kept.
cp=$(CLASSPATH="$WORK/mine.jar" "$SPY" --print-classpath)
case "$cp" in *":$WORK/mine.jar") ;; *) fail "CLASSPATH not appended: '$cp'" ;; esac
log "SALAMANDER_LCMTYPES_JAR and CLASSPATH ok"

# The Java command line, through a stand-in java that records its arguments.
cat >fake-java <<EOF
#!/bin/sh
for a in "\$@"; do printf '%s\n' "\$a"; done >"$WORK/java.args"
EOF
chmod +x fake-java
URL='udpm://239.255.76.99:7699?ttl=0'
for form in "--lcm-url $URL" "-l $URL" "--lcm-url=$URL"; do
  # shellcheck disable=SC2086
  DISPLAY=:0 JAVA="$WORK/fake-java" "$SPY" $form --extra-option || fail "$form: exited with $?"
  grep -qx "lcm.spy.Spy" java.args || fail "$form: lcm.spy.Spy not started: $(cat java.args)"
  grep -qx -- "--lcm-url=$URL" java.args || fail "$form: URL not passed as --lcm-url=URL: $(cat java.args)"
  grep -qx -- "--extra-option" java.args || fail "$form: other options not passed on"
  grep -qx -- "-Djava.net.preferIPv4Stack=true" java.args || fail "$form: no -Djava.net.preferIPv4Stack=true"
  ! grep -qx -- "-Xincgc" java.args || fail "$form: -Xincgc passed (Java 17 rejects it)"
  n=$(grep -c . java.args)
  [ "$(tail -n 2 java.args | head -n 1)" = "--lcm-url=$URL" ] || fail "$form: URL not right after lcm.spy.Spy"
  log "'$form' -> $(tr '\n' ' ' <java.args | sed "s|$WORK/||g") ($n args)"
done
rc=0
"$SPY" --lcm-url >missing.out 2>&1 || rc=$?
[ $rc -ne 0 ] || fail "--lcm-url without a URL accepted"
echo "PASS"
