#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang (-DQUADSAG_FUZZ=ON, ASan+UBSan) and runs
# each for N seconds:  tools/fuzz/run.sh [--seconds N] [--seed S] [--list] [TARGET...]
# --seed S (S > 0) makes libFuzzer's mutations repeat from run to run (CI); default random.
# Build folder: $QUADSAG_FUZZ_BUILD_DIR, else $QUADSAG_BUILD_DIR-fuzz, else <repo>/build-fuzz.
# Per target it prints the executions and whether it crashed; a crashing input is kept in the run
# folder (<build>/runs/fuzz-<time>/<target>/crash-*). Exit 1 when any target crashed.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
if [[ -n "${QUADSAG_FUZZ_BUILD_DIR:-}" ]]; then
  build="$QUADSAG_FUZZ_BUILD_DIR"
elif [[ -n "${QUADSAG_BUILD_DIR:-}" ]]; then
  build="$QUADSAG_BUILD_DIR-fuzz"
else
  build="$repo/build-fuzz"
fi
all_targets=(messages lcm_schema lcm_decode scenario graph config tree_xml log)
seconds=60
seed=0
targets=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seconds) seconds="${2:?--seconds needs a number}"; shift 2 ;;
    --seed) seed="${2:?--seed needs a number}"; shift 2 ;;
    --list) printf '%s\n' "${all_targets[@]}"; exit 0 ;;
    -h | --help) sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "fuzz: unknown flag $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[[ "$seconds" =~ ^[0-9]+$ && "$seconds" -gt 0 ]] || { echo "fuzz: --seconds N, N > 0" >&2; exit 2; }
[[ "$seed" =~ ^[0-9]+$ ]] || { echo "fuzz: --seed S, S >= 0 (0: random)" >&2; exit 2; }
[[ ${#targets[@]} -gt 0 ]] || targets=("${all_targets[@]}")
for t in "${targets[@]}"; do
  [[ " ${all_targets[*]} " == *" $t "* ]] || { echo "fuzz: no target '$t' (--list)" >&2; exit 2; }
done

cxx="${QUADSAG_FUZZ_CXX:-$(command -v clang++-14 || command -v clang++ || true)}"
cc="${QUADSAG_FUZZ_CC:-$(command -v clang-14 || command -v clang || true)}"
[[ -n "$cxx" && -n "$cc" ]] || { echo "fuzz: needs clang (tools/install-deps.sh)" >&2; exit 2; }
if [[ ! -f "$build/build.ninja" ]]; then
  cmake -S "$repo" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_C_COMPILER="$cc" \
    -DQUADSAG_FUZZ=ON -DQUADSAG_DEBUG_INFO="${QUADSAG_DEBUG_INFO:-lines}" >&2 ||
    { echo "fuzz: configuring $build failed" >&2; exit 2; }
fi
build_targets=(quadsag_fuzz_make_seeds)
for t in "${targets[@]}"; do build_targets+=("fuzz_$t"); done
nice -n 10 cmake --build "$build" -j "${QUADSAG_JOBS:-$(nproc)}" --target "${build_targets[@]}" >&2 ||
  { echo "fuzz: build failed" >&2; exit 2; }

seeds="$build/fuzz-seeds"
"$build/bin/quadsag_fuzz_make_seeds" "$seeds" || { echo "fuzz: writing the seeds failed" >&2; exit 2; }
run="${QUADSAG_RUN_ROOT:-$build/runs}/fuzz-$(date +%Y%m%d-%H%M%S)"
mkdir -p "$run"

# Seeds beyond the committed corpus: the generated binaries and the live files of configs/.
extra_seeds() {
  case "$1" in
    messages | lcm_decode | log) echo "$seeds/$1" ;;
    lcm_schema) echo "$repo/lcmtypes $repo/libs/lcmreflect/test/lcm" ;;
    scenario) echo "$repo/configs/scenarios" ;;
    graph) echo "$repo/configs/graphs" ;;
    config) echo "$repo/configs/controllers $repo/configs/perception $repo/configs/robot" ;;
    tree_xml) echo "$repo/configs/trees" ;;
  esac
}

echo "fuzz: ${#targets[@]} target(s), ${seconds} s each, seed ${seed/#0/random}; run folder $run"
printf '%-12s %12s %10s %8s  %s\n' target executions exec/s corpus result
crashed=0
for t in "${targets[@]}"; do
  out="$run/$t"
  mkdir -p "$out/corpus"
  read -r -a dirs <<<"$(extra_seeds "$t")"
  # The committed seeds, where a target has any (git keeps no empty folder: lcm_decode's seeds
  # are all generated, and libFuzzer exits on a corpus folder that does not exist).
  [[ -d "$repo/tests/fuzz/corpus/$t" ]] && dirs=("$repo/tests/fuzz/corpus/$t" "${dirs[@]}")
  status=0
  # -timeout: one input taking 10 s is a finding (a hang); -rss_limit_mb: so is 2 GB.
  "$build/bin/fuzz_$t" -max_total_time="$seconds" -seed="$seed" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$out/" "$out/corpus" "${dirs[@]}" \
    >"$out/fuzz.log" 2>&1 || status=$?
  execs="$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$out/fuzz.log" | grep -oE '[0-9]+$' |
           tail -n1 || true)"
  rate="$(grep -oE 'stat::average_exec_per_sec: *[0-9]+' "$out/fuzz.log" | grep -oE '[0-9]+$' |
          tail -n1 || true)"
  units="$(find "$out/corpus" -type f | wc -l)"
  artifacts="$(find "$out" -maxdepth 1 -type f \( -name 'crash-*' -o -name 'leak-*' -o \
               -name 'timeout-*' -o -name 'oom-*' \) | sort | paste -sd' ' -)"
  if [[ $status -ne 0 || -n "$artifacts" ]]; then
    crashed=1
    result="CRASH (exit $status) ${artifacts:-see $out/fuzz.log}"
  else
    result="ok"
  fi
  printf '%-12s %12s %10s %8s  %s\n' "$t" "${execs:-?}" "${rate:-?}" "$units" "$result"
done
echo "fuzz: logs in $run/<target>/fuzz.log"
exit "$crashed"
