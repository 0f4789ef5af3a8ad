# Sourced (bash) by the live LCM tests. Never touches the host's network namespace:
#
#   source netns.sh
#   salamander_enter_netns "$@"   # re-runs the calling script in a new network namespace
#                                 # (unshare -n as root, unshare -rn otherwise), then there:
#                                 # brings lo up and routes 224.0.0.0/4 to lo
#
# Inside, multicast with ttl=0 (LCM_URL below) stays on that private lo. The test exits with 77
# (ctest SKIP_RETURN_CODE) when no namespace can be made (no unshare, not permitted).

LCM_URL='udpm://239.255.76.67:7667?ttl=0'
SKIP=77

log() { echo "[$(date +%H:%M:%S.%N | cut -c1-12)] $*"; }
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
skip() {
  echo "SKIP: $*" >&2
  exit $SKIP
}

salamander_enter_netns() {
  if [ -z "${SALAMANDER_NETNS_PARENT:-}" ]; then
    command -v unshare >/dev/null || skip "unshare (util-linux) not installed"
    command -v ip >/dev/null || skip "ip (iproute2) not installed"
    local flags=-n
    [ "$(id -u)" -eq 0 ] || flags=-rn
    unshare $flags true 2>/dev/null || skip "cannot create a network namespace (unshare $flags)"
    exec env SALAMANDER_NETNS_PARENT="$(readlink /proc/self/ns/net)" unshare $flags bash "$0" "$@"
  fi
  # In the new namespace: make sure it really is another one before changing any route.
  local here
  here=$(readlink /proc/self/ns/net)
  [ -n "$here" ] && [ "$here" != "$SALAMANDER_NETNS_PARENT" ] ||
    fail "not in a new network namespace ($here); refusing to touch routes"
  ip link set lo up
  ip route add 224.0.0.0/4 dev lo
  log "network namespace $here (host $SALAMANDER_NETNS_PARENT): lo up, 224.0.0.0/4 via lo"
}

# wait_for CMD... TIMEOUT_S: polls CMD every 0.1 s until it succeeds; 1 on timeout.
wait_for() {
  local timeout=${*: -1}
  local cmd=("${@:1:$#-1}")
  local end=$((SECONDS + ${timeout%.*} + 1))
  until "${cmd[@]}"; do
    [ "$SECONDS" -lt "$end" ] || return 1
    sleep 0.1
  done
}

# The processes a test started, ended by pid at exit (never by name).
_started_pids=()
started() { _started_pids+=("$1"); }
stop_started() {
  local p
  for p in "${_started_pids[@]}"; do
    if kill -0 "$p" 2>/dev/null; then
      kill -TERM "$p" 2>/dev/null || true
    fi
  done
  for p in "${_started_pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -0 "$p" 2>/dev/null && kill -KILL "$p" 2>/dev/null || true
  done
  _started_pids=()
}
