#!/usr/bin/env bash
# CI step (after tools/sag test): every fuzz target for a short time in a clean clang build.
#   tools/ci/fuzz.sh   (QUADSAG_CI_FUZZ_SECONDS per target, default 8; QUADSAG_CI_FUZZ_SEED,
#   default 1: CI replays the same mutations, so a run that lands does not fail the next one by
#   luck; the long runs of tools/sag fuzz draw a random seed and look further)
# Prints the time budget, the per-target executions (tools/fuzz/run.sh) and the time it took.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
seconds="${QUADSAG_CI_FUZZ_SECONDS:-8}"  # a smoke test: the long runs are tools/sag fuzz
seed="${QUADSAG_CI_FUZZ_SEED:-1}"
targets="$("$repo/tools/fuzz/run.sh" --list | wc -l)"
start=$SECONDS
echo "ci fuzz: $targets targets x ${seconds} s of fuzzing, plus the clang build (measured about" \
     "12 min on 2 shared cores, see README 'Sanitizers and fuzzing')"
status=0
"$repo/tools/fuzz/run.sh" --seconds "$seconds" --seed "$seed" || status=$?
echo "ci fuzz: $((SECONDS - start)) s in all; exit $status"
exit "$status"
