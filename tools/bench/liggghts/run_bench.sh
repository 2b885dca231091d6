#!/usr/bin/env bash
# The LIGGGHTS anchor alone: settles the bed of in.settle once (if WORK_DIR/out/settled.restart is
# missing), then times in.bench for every case and rank count, each rank wrapped by GNU time for
# its peak RSS, and prints the table of parse_logs.py (the numbers of docs/liggghts-reference.md).
# For LIGGGHTS and fluidbed side by side use tools/bench_liggghts.sh instead.
# Usage: tools/bench/liggghts/run_bench.sh
#   env: REPS (3)  NSTEPS (10000)  NPS ("1 2": MPI ranks)  CASES ("dense agitated")
#        WORK_DIR (where the inputs are copied and out/ is written; default ./liggghts-bench)
# Needs liggghts, mpirun and /usr/bin/time (tools/setup.sh --with-bench).
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
command -v liggghts >/dev/null && command -v mpirun >/dev/null || {
  echo "run_bench: liggghts and mpirun are needed (tools/setup.sh --with-bench)" >&2; exit 2; }
WORK_DIR=${WORK_DIR:-$PWD/liggghts-bench}
mkdir -p "$WORK_DIR"
cp "$HERE"/in.* "$HERE"/parse_logs.py "$WORK_DIR"/
cd "$WORK_DIR"
REPS=${REPS:-3}; NSTEPS=${NSTEPS:-10000}; NPS=${NPS:-"1 2"}; CASES=${CASES:-"dense agitated"}
RUNAS=""; [ "$(id -u)" = 0 ] && RUNAS="--allow-run-as-root"
MPIRUN="mpirun $RUNAS --bind-to core"
mkdir -p out

if [ ! -f out/settled.restart ]; then
  echo "== settling (80000 steps, 2 ranks)"
  $MPIRUN -np 2 liggghts -in in.settle -var nsettle 80000 -log out/settle.log -screen none
fi

for rep in $(seq 1 "$REPS"); do
  for np in $NPS; do
    for c in $CASES; do
      tag=${c}_np${np}_r${rep}
      echo "== $tag"
      $MPIRUN -np "$np" sh -c '/usr/bin/time -v -o out/mem_'"$tag"'.$OMPI_COMM_WORLD_RANK liggghts -in in.bench -var case '"$c"' -var nsteps '"$NSTEPS"' -log out/'"$tag"'.log -screen none'
    done
  done
done
/usr/bin/python3 parse_logs.py out
