#!/usr/bin/env bash
# Integration test of the log tools on a real lcm-logger log. All LCM traffic stays in a private
# network namespace with loopback multicast.
#   run_logtools_test.sh QUADSAG_LOG QUADSAG_TOP FIXTURE WORKDIR
set -euo pipefail

if [[ "${1:-}" != "--inside" ]]; then
  if ! unshare --net true 2>/dev/null; then
    echo "SKIP: cannot create a network namespace (unshare --net needs privileges)"
    exit 77
  fi
  exec timeout 60 unshare --net bash "$0" --inside "$@"
fi
shift
LOG_TOOL=$1 TOP_TOOL=$2 FIXTURE=$3 WORK=$4
ip link set lo up multicast on
ip route add 224.0.0.0/4 dev lo
export LCM_DEFAULT_URL='udpm://239.255.76.67:7667?ttl=0'

rm -rf "$WORK" && mkdir -p "$WORK"
LOG=$WORK/test.lcmlog
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

lcm-logger -f "$LOG" > "$WORK/logger.out" 2>&1 &
logger_pid=$!
sleep 0.5  # let lcm-logger subscribe before the first message

"$FIXTURE" publish > "$WORK/publisher.out" &
publisher_pid=$!
sleep 0.3  # top listens while the publisher is in full swing
"$TOP_TOOL" --once --interval 1.2 > "$WORK/top.out" 2> "$WORK/top.err" &
top_pid=$!
wait "$publisher_pid" || fail "publisher exited with $?"
wait "$top_pid" || fail "quadsag_top exited with $?"
cat "$WORK/publisher.out"

# SIGINT, then wait: lcm-logger loses the tail of the log when killed hard.
kill -INT "$logger_pid"
for _ in $(seq 50); do
  kill -0 "$logger_pid" 2>/dev/null || break
  sleep 0.1
done
if kill -0 "$logger_pid" 2>/dev/null; then
  kill -KILL "$logger_pid"
  fail "lcm-logger did not stop on SIGINT within 5 s"
fi
wait "$logger_pid" || true

echo "--- quadsag_log export --list"
"$LOG_TOOL" export "$LOG" --list | tee "$WORK/list.out"
list_line() { grep -E "^$1 " "$WORK/list.out" || true; }
for spec in "ROBOT_STATE 400 quadsag.robot_state_t 150 250" "DETECTIONS 40 quadsag.detections_t 15 25" \
            "HEARTBEAT 10 quadsag.heartbeat_t 3 7"; do
  read -r channel count type low high <<< "$spec"
  line=$(list_line "$channel")
  read -r _ n rate _ t <<< "$line"
  [[ "$n" == "$count" ]] || fail "--list: $channel has '$n' messages, expected $count"
  [[ "$t" == "$type" ]] || fail "--list: $channel type '$t', expected $type"
  awk -v r="$rate" -v lo="$low" -v hi="$high" 'BEGIN { exit !(r >= lo && r <= hi) }' ||
    fail "--list: $channel rate '$rate' not in [$low, $high]"
done
list_line GARBAGE | grep -q "unknown 0x" || fail "--list: GARBAGE not shown as unknown type"

echo "--- quadsag_log export --csv"
for channel in ROBOT_STATE DETECTIONS; do
  "$LOG_TOOL" export "$LOG" --channel "$channel" --csv --out "$WORK/$channel.csv" ||
    fail "export $channel exited with $?"
  "$FIXTURE" check-csv "$channel" "$WORK/$channel.csv" || fail "check-csv $channel"
done
# CSV on standard output is the same as with --out.
"$LOG_TOOL" export "$LOG" --channel DETECTIONS 2> /dev/null | cmp -s - "$WORK/DETECTIONS.csv" ||
  fail "CSV on stdout differs from --out"

echo "--- quadsag_log export --jsonl"
"$LOG_TOOL" export "$LOG" --channel HEARTBEAT --jsonl --out "$WORK/heartbeat.jsonl" ||
  fail "export HEARTBEAT --jsonl exited with $?"
[[ $(wc -l < "$WORK/heartbeat.jsonl") == 10 ]] || fail "heartbeat.jsonl has $(wc -l < "$WORK/heartbeat.jsonl") lines"
for k in 0 9; do
  grep -q "\"counter_values\[0\]\":$k}" "$WORK/heartbeat.jsonl" || fail "no heartbeat with counter $k"
done
grep -q '"process":"test_publisher"' "$WORK/heartbeat.jsonl" || fail "process name not in JSONL"
"$LOG_TOOL" export "$LOG" --channel DETECTIONS --jsonl --out "$WORK/detections.jsonl" 2> /dev/null ||
  fail "export DETECTIONS --jsonl exited with $?"
grep -q '"detections\[1\].class_name":"obj,1"' "$WORK/detections.jsonl" ||
  fail "DETECTIONS JSONL lacks a class name"

echo "--- errors"
set +e
"$LOG_TOOL" export "$LOG" --channel NO_SUCH_CHANNEL > /dev/null 2> "$WORK/err1"
rc=$?
set -e
[[ $rc == 1 ]] && grep -q "'NO_SUCH_CHANNEL' is not in" "$WORK/err1" || fail "unknown channel: rc=$rc $(cat "$WORK/err1")"
set +e
"$LOG_TOOL" export "$WORK/missing.lcmlog" --channel X > /dev/null 2> "$WORK/err2"
rc=$?
set -e
[[ $rc == 1 ]] && grep -q "no such file" "$WORK/err2" || fail "missing log: rc=$rc $(cat "$WORK/err2")"
set +e
"$LOG_TOOL" export "$LOG" --channel GARBAGE --strict > "$WORK/garbage.csv" 2> "$WORK/err3"
rc=$?
"$LOG_TOOL" export "$LOG" --channel ROBOT_STATE_CUT > /dev/null 2> "$WORK/err4"
rc4=$?
set -e
cat "$WORK/err3" "$WORK/err4"
[[ $rc == 3 ]] || fail "--strict with undecodable events: rc=$rc, expected 3"
grep -q "5 of 5 events on 'GARBAGE' could not be decoded" "$WORK/err3" || fail "GARBAGE drop count"
grep -q "5 unknown fingerprint" "$WORK/err3" || fail "GARBAGE drop reason"
[[ $rc4 == 0 ]] || fail "undecodable events without --strict: rc=$rc4, expected 0"
grep -q "3 truncated" "$WORK/err4" || fail "ROBOT_STATE_CUT drop reason"

echo "--- quadsag_top --once"
cat "$WORK/top.out" "$WORK/top.err"
top_rate() { awk -v c="$1" '$1 == c { print $3 }' "$WORK/top.out"; }
top_type() { awk -v c="$1" '$1 == c { print $2 }' "$WORK/top.out"; }
for spec in "ROBOT_STATE quadsag.robot_state_t 120 280" "DETECTIONS quadsag.detections_t 10 30"; do
  read -r channel type low high <<< "$spec"
  rate=$(top_rate "$channel")
  [[ "$(top_type "$channel")" == "$type" ]] || fail "top: $channel type '$(top_type "$channel")'"
  awk -v r="$rate" -v lo="$low" -v hi="$high" 'BEGIN { exit !(r != "" && r >= lo && r <= hi) }' ||
    fail "top: $channel rate '$rate' not in [$low, $high]"
done
grep -Eq '^test_publisher +4242 RUNNING' "$WORK/top.out" || fail "top: no heartbeat row for test_publisher"
grep -q "ROBOT_STATE.dropped=" "$WORK/top.out" || fail "top: heartbeat counters missing"

if (( failures > 0 )); then
  echo "$failures check(s) failed; files in $WORK"
  exit 1
fi
echo "all log-tools checks passed"
