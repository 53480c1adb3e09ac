#!/usr/bin/env bash
# A benchmark batch as a Slurm array job: task i runs shard i+1 of N (N = the array's size)
# inside the project's image and writes <OUT>/shard-<i+1>; the same script with MERGE=1, as a
# job that depends on the array, merges the shards into <OUT>/merged (report.md).
# See tools/run/cluster/README.md. Submit from anywhere; nothing here needs the repository.
#
#   jid=$(sbatch --parsable --array=0-9 --export=ALL,OUT=/shared/quadsag/sag-200,COUNT=200 \
#         tools/run/cluster/slurm_batch.sbatch)
#   sbatch --dependency=afterok:$jid --export=ALL,OUT=/shared/quadsag/sag-200,MERGE=1 \
#         tools/run/cluster/slurm_batch.sbatch
#
# Settings (environment): OUT (required, on a file system every node sees), BENCHMARK (default
# configs/benchmarks/sag.yaml, a path inside the image or under OUT), COUNT (default 200), SEED
# (default 1), JOBS (runs at a time per task, default 1: a run keeps 2 cores busy), KEEP (logs
# kept: all|failed|none, default failed), CONTAINER (apptainer|singularity|docker|none, default:
# the first found), IMAGE (apptainer/singularity: a .sif file, default quadsag.sif; docker: an
# image name, default quadsag), DRY_RUN=1 prints the command instead of running it.
#SBATCH --job-name=quadsag-batch
#SBATCH --cpus-per-task=2
#SBATCH --mem=4G
#SBATCH --time=04:00:00
#SBATCH --output=quadsag-batch-%A_%a.out
set -euo pipefail

: "${OUT:?set OUT to a folder on the shared file system}"
BENCHMARK="${BENCHMARK:-configs/benchmarks/sag.yaml}"
COUNT="${COUNT:-200}"
SEED="${SEED:-1}"
JOBS="${JOBS:-1}"
KEEP="${KEEP:-failed}"
REPO_IN_IMAGE=/opt/quadsag  # WORKDIR of the Dockerfile

if [[ -z "${CONTAINER:-}" ]]; then
  for c in apptainer singularity docker; do
    if command -v "$c" >/dev/null 2>&1; then CONTAINER="$c"; break; fi
  done
fi
CONTAINER="${CONTAINER:-none}"

# in_image CMD...: runs CMD in the image with OUT mounted at the same path.
in_image() {
  local cmd
  case "$CONTAINER" in
    apptainer | singularity)
      cmd=("$CONTAINER" exec --bind "$OUT:$OUT" --pwd "$REPO_IN_IMAGE" "${IMAGE:-quadsag.sif}" "$@") ;;
    docker)
      # Its own network namespace per container: the runs' LCM traffic stays inside.
      cmd=(docker run --rm -v "$OUT:$OUT" -w "$REPO_IN_IMAGE" "${IMAGE:-quadsag}" "$@") ;;
    none)
      cmd=("$@") ;;  # on the node itself, from a checkout (run from its root)
    *)
      echo "slurm_batch: unknown CONTAINER '$CONTAINER'" >&2; exit 2 ;;
  esac
  if [[ "${DRY_RUN:-0}" == 1 ]]; then
    printf '%q ' "${cmd[@]}"; echo
  else
    "${cmd[@]}"
  fi
}

mkdir -p "$OUT"
if [[ "${MERGE:-0}" == 1 ]]; then
  shopt -s nullglob
  shards=("$OUT"/shard-*)
  [[ ${#shards[@]} -gt 0 ]] || { echo "slurm_batch: no $OUT/shard-* to merge" >&2; exit 2; }
  # The merge checks the shards: one benchmark, count and seed, no overlap, none missing.
  in_image tools/sag batch --merge "${shards[@]}" --out "$OUT/merged"
  exit
fi

: "${SLURM_ARRAY_TASK_ID:?submit as an array job (sbatch --array=0-N-1), or set MERGE=1}"
: "${SLURM_ARRAY_TASK_COUNT:?submit as an array job (sbatch --array=0-N-1)}"
K=$((SLURM_ARRAY_TASK_ID + 1))
N=$SLURM_ARRAY_TASK_COUNT
in_image tools/sag batch --benchmark "$BENCHMARK" --count "$COUNT" --seed "$SEED" \
  --jobs "$JOBS" --keep "$KEEP" --shard "$K/$N" --out "$OUT/shard-$K"
