#!/usr/bin/env bash
# tools/sag bench: builds and runs every benchmark, runs the demo once in lockstep and replays
# its log, then prints one table: each figure beside its aim (tools/bench/README.md).
#   tools/bench/bench.sh [--out DIR] [--quick] [--only REGEX] [--no-graph] [--keep-log]
# --quick      benchmarks without an explicit MinTime run 0.05 s each (a smoke test of the tool)
# --only REGEX only the benchmark programs whose name matches
# --no-graph   leave out the demo run and the replays
# --keep-log   keep the demo run's bus.lcmlog (about 9 MB per sim second with raw frames)
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${QUADSAG_BUILD_DIR:-$repo/build}"
out="" quick=0 only="" graph=1 keep_log=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --quick) quick=1; shift ;;
    --only) only="$2"; shift 2 ;;
    --no-graph) graph=0; shift ;;
    --keep-log) keep_log=1; shift ;;
    -h | --help) sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
out="${out:-$build/bench-runs/$(date +%Y%m%d-%H%M%S)}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"

say() { echo "bench: $*" >&2; }
load() { cut -d' ' -f1-3 /proc/loadavg; }

[[ -f "$build/build.ninja" ]] || cmake -S "$repo" -B "$build" -G Ninja >/dev/null
cmake -S "$repo" -B "$build" -DQUADSAG_BENCHMARKS=ON >/dev/null
targets=(benchmarks quadsag_bench_report)
if [[ $graph == 1 ]]; then
  targets+=(quadsag_run quadsag_launch quadsag_simulator quadsag_trunk_controller
            quadsag_arm_controller quadsag_detector quadsag_grasp_generator quadsag_supervisor
            quadsag_replay)
fi
say "building ${targets[*]} in $build"
cmake --build "$build" --target "${targets[@]}" >&2 ||
  { say "the build failed (above); nothing measured"; exit 1; }

echo "load average at start: $(load)" | tee "$out/load.txt" >&2
git -C "$repo" rev-parse --short HEAD > "$out/commit.txt" 2>/dev/null || true
extra=()
[[ $quick == 1 ]] && extra+=(--benchmark_min_time=0.05)
status=0
for prog in "$build"/bench/*_benchmark; do
  name="$(basename "$prog")"
  [[ -z "$only" || "$name" =~ $only ]] || continue
  say "$name"
  # The bus benchmarks send on a multicast loopback: inside a private network namespace.
  wrap=()
  [[ "$name" == bus_benchmark ]] && wrap=("$repo/tools/isolated")
  if ! "${wrap[@]}" "$prog" --benchmark_out="$out/$name.json" --benchmark_out_format=json \
       "${extra[@]}" > "$out/$name.txt" 2>&1; then
    say "$name failed (exit status in $out/$name.txt); its rows stay empty"
    status=1
  fi
done

if [[ $graph == 1 ]]; then
  scenario="$repo/configs/scenarios/thesis/grasp_bottle_ground.yaml"
  say "the demo in lockstep: $scenario"
  cd "$repo"
  "$build/bin/quadsag_run" run "$scenario" --log "$out/run" > "$out/run.json" 2> "$out/run.err" ||
    say "the demo run did not grasp: $(cat "$out/run.json")"
  if [[ -f "$out/run/bus.lcmlog" ]]; then
    for node in arm_controller trunk_controller; do
      say "replay of the $node"
      "$build/bin/quadsag_replay" replay "$out/run/bus.lcmlog" --node "$node" --quiet \
        > "$out/replay_$node.txt" 2>&1 || say "replay $node: see $out/replay_$node.txt"
    done
  fi
fi
echo "load average at end: $(load)" | tee -a "$out/load.txt" >&2

"$build/bin/quadsag_bench_report" "$out" --out "$out/report.md" || status=1
echo
cat "$out/load.txt"
echo "commit $(cat "$out/commit.txt" 2>/dev/null); files in $out"
if [[ $keep_log == 0 && -f "$out/run/bus.lcmlog" ]]; then rm -f "$out/run/bus.lcmlog"; fi
exit "$status"
