#!/usr/bin/env bash
# Live replay: plays a log's inputs for NODE with lcm-logplayer into the real process
# (quadsag_<NODE>), records what it publishes with lcm-logger, and compares that with the log's
# outputs (quadsag_replay compare). Run it in a private network namespace:
#   tools/sag replay --live LOG --node NODE [--speed X] [--process-args "ARGS"] [compare flags]
# (tools/sag wraps it in tools/isolated). A private LCM port keeps other runs out.
set -euo pipefail
[[ $# -ge 2 ]] || { echo "usage: live_replay.sh BIN_DIR LOG --node NODE [...]" >&2; exit 2; }
bin="$1"; log="$2"; shift 2
[[ -f "$log" ]] || { echo "live replay: no log '$log'" >&2; exit 2; }
log="$(realpath "$log")"
node="" speed=1 process_args="" compare=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --node) node="${2:?--node needs a value}"; shift 2 ;;
    --speed) speed="${2:?--speed needs a value}"; shift 2 ;;
    --process-args) process_args="${2:-}"; shift 2 ;;
    *) compare+=("$1"); shift ;;
  esac
done
[[ -n "$node" ]] || { echo "live replay: missing --node" >&2; exit 2; }
channels="$("$bin/quadsag_replay" channels --node "$node")" || exit 2
inputs="$(sed -n 1p <<<"$channels")"
outputs="$(sed -n 2p <<<"$channels")"
cd "$(dirname "${BASH_SOURCE[0]}")/../.."  # the processes' default configs are repo-relative
work="$(mktemp -d /tmp/quadsag-live-replay-XXXXXX)"
url="udpm://239.255.76.67:$((20000 + $$ % 20000))?ttl=0&recv_buf_size=4194304"
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -INT "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
}
trap cleanup EXIT
lcm-logger -q -f --lcm-url="$url" --channel="$outputs" "$work/outputs.lcmlog" & pids+=($!)
# shellcheck disable=SC2086  # process_args is a word list on purpose
"$bin/quadsag_$node" --lcm-url "$url" $process_args > "$work/$node.log" 2>&1 & node_pid=$!
sleep 1.5  # the process subscribes, the logger opens its file
kill -0 "$node_pid" 2>/dev/null || { cat "$work/$node.log" >&2; echo "live replay: quadsag_$node died" >&2; exit 2; }
echo "live replay: playing $log ($inputs) into quadsag_$node at ${speed}x"
lcm-logplayer -l "$url" -e "$inputs" -s "$speed" "$log"
sleep 0.5
kill -INT "$node_pid"; wait "$node_pid" || true
cleanup; pids=()
echo "live replay: recorded $work/outputs.lcmlog"
"$bin/quadsag_replay" compare "$log" "$work/outputs.lcmlog" --node "$node" "${compare[@]}"
