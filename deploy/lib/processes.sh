# Sourced by deploy/rig.sh and deploy/rig-hosts.sh: the services they started, stopped in reverse
# order (downstream last, so the monitor sees every frame the gateway writes). The caller keeps
# the arrays `pids` and `names` (one entry a service, in start order) and defines `say`.

stopping=0
stop_all() {
  [[ $stopping -eq 1 ]] && return
  stopping=1
  local i pid deadline
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    pid="${pids[i]}"
    kill -TERM "$pid" 2>/dev/null || true
    deadline=$((SECONDS + 15))
    while kill -0 "$pid" 2>/dev/null && [[ $SECONDS -lt $deadline ]]; do sleep 0.1; done
    if kill -0 "$pid" 2>/dev/null; then
      say "${names[i]} did not stop within 15 s: killing it"
      kill -KILL "$pid" 2>/dev/null || true
    fi
    wait "$pid" 2>/dev/null || true
  done
}
trap 'stop_all' EXIT
trap 'say "stopping"; stop_all; exit 0' INT TERM
