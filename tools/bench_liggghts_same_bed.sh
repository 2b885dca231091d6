#!/usr/bin/env bash
# LIGGGHTS and fluidbed on one and the same dense sphere bed, interleaved (no settling of either code):
# the bed file (default: fluidbed bench dem's cached sphere bed) is written as a LIGGGHTS data file
# (positions; LIGGGHTS' histories start at zero) and timed with tools/bench/liggghts/in.samebed
# (the anchor's in.params / in.model);
# fluidbed runs `bench dem --state dense` on its cached bed (the same file by default).
# MODE=coupled times fluidbed's whole coupled step instead (`bench coupled`, DEM sub-cycle, deposition,
# fluid step, interpolation, closures, from a developed bubbling state) against LIGGGHTS's DEM alone
# on the dense bed of the same particles (default: the shipped AR-1 study bed), per particle and DEM
# step (docs/performance.md).
# Usage: tools/bench_liggghts_same_bed.sh [BUILD_DIR]     (default build/)
#   env: BED (a sphere particle-state file)  REPS (3)  NSTEPS (1000)  NPS ("1 2")  STATE (dense | agitated:
#        0.95 m g upward and velocities redrawn from N(0, 0.3 m/s) every 100 steps, the redraw untimed,
#        as in.bench of the anchor)
#        WORK_DIR (default ./liggghts-bench, gitignored)
#        MODE (dem | coupled); coupled: CASE (cases/mema2020/ar1.json), U (u_over_umf, 2.9),
#        FROM (a run folder whose last checkpoint is the developed state; default bench coupled's own),
#        NCOUPLE (timed coupling steps, 100)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${1:-build}
FLUIDBED=$(cd "$BUILD" && pwd)/fluidbed
ANCHOR="$ROOT/tools/bench/liggghts"
[ -x "$FLUIDBED" ] || { echo "bench_liggghts_same_bed: $FLUIDBED not found; build first" >&2; exit 2; }
command -v liggghts >/dev/null && command -v mpirun >/dev/null || {
  echo "bench_liggghts_same_bed: liggghts and mpirun are needed (tools/setup.sh --with-bench)" >&2; exit 2; }
REPS=${REPS:-3}; NSTEPS=${NSTEPS:-1000}; NPS=${NPS:-"1 2"}; STATE=${STATE:-dense}; MODE=${MODE:-dem}
[[ "$STATE" == dense || "$STATE" == agitated ]] || { echo "bench_liggghts_same_bed: STATE must be dense or agitated" >&2; exit 2; }
[[ "$MODE" == dem || "$MODE" == coupled ]] || { echo "bench_liggghts_same_bed: MODE must be dem or coupled" >&2; exit 2; }
WORK_DIR=${WORK_DIR:-$PWD/liggghts-bench}
CACHE=${XDG_CACHE_HOME:-$HOME/.cache}/fluidbed
if [ "$MODE" = coupled ]; then
  CASE=$(realpath "${CASE:-$ROOT/cases/mema2020/ar1.json}"); U=${U:-2.9}; NCOUPLE=${NCOUPLE:-100}
  COUPLED=("$FLUIDBED" bench coupled "$CASE" --set "/fluid/inlet/u_over_umf=$U")
  [ -n "${FROM:-}" ] && COUPLED+=(--from "$(realpath "$FROM")")
  BED=${BED:-$ROOT/cases/mema2020/beds/ar1.seed1.h5}
  "${COUPLED[@]}" --steps 1 --json > /dev/null  # develops and caches the state once (untimed)
else
  "$FLUIDBED" bench dem --shape sphere --state dense --steps 100 --json > /dev/null  # settles and caches once
  BED=${BED:-$(ls -t "$CACHE"/bench-dem-sphere-*.h5 | head -1)}
fi
BED=$(realpath "$BED")
mkdir -p "$WORK_DIR/out"
cp "$ANCHOR"/in.params "$ANCHOR"/in.model "$ANCHOR"/in.samebed "$WORK_DIR"/
/usr/bin/python3 - "$BED" "$WORK_DIR/bed.data" <<'PY'
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r") as f:
    g = f["particles"]
    if str(g.attrs["shape"]) not in ("sphere", "b'sphere'"):
        sys.exit("bench_liggghts_same_bed: %s is not a sphere bed" % sys.argv[1])
    x, d, rho = np.asarray(g["position"]), float(g.attrs["diameter"]), float(g.attrs["density"])
with open(sys.argv[2], "w") as o:
    o.write("fluidbed bed %s\n\n%d atoms\n2 atom types\n\n0 0.15 xlo xhi\n0 0.15 ylo yhi\n0 1.05 zlo zhi\n\nAtoms\n\n" % (sys.argv[1], len(x)))
    for k, p in enumerate(x):
        o.write("%d 1 %.17g %.17g %.17g %.17g %.17g\n" % (k + 1, d, rho, p[0], p[1], p[2]))
PY
RUNAS=""; [ "$(id -u)" = 0 ] && RUNAS="--allow-run-as-root"
cd "$WORK_DIR"
: > out/samebed.txt
for rep in $(seq 1 "$REPS"); do
  for np in $NPS; do
    echo "== rep $rep, $np ranks/threads; $(uptime)" >&2
    mpirun $RUNAS --bind-to core -np "$np" liggghts -in in.samebed -var nsteps "$NSTEPS" -var state "$STATE" -log "out/samebed_np${np}_r${rep}.log" -screen none
    # every "Loop time of T on P procs for S steps with N atoms" line (one, or one per agitated segment)
    l=$(grep "Loop time" "out/samebed_np${np}_r${rep}.log" | awk '{t += $4; s += $9; n = $12} END {print t / s / n * 1e6}')
    c=$(grep -B1 "Loop time" "out/samebed_np${np}_r${rep}.log" | grep -v "Loop time" | grep -v "^--" | awk '{c += $7; k++} END {print c / k}')
    echo "== $(uptime)" >&2
    if [ "$MODE" = coupled ]; then  # second field: simulated seconds per wall hour
      f=$("${COUPLED[@]}" --threads "$np" --steps "$NCOUPLE" --json |
          /usr/bin/python3 -c 'import json,sys; r=json.load(sys.stdin); print(r["us_per_particle_step"], r["simulated_s_per_wall_hour"])')
    else
      f=$("$FLUIDBED" bench dem --shape sphere --state "$STATE" --threads "$np" --steps "$NSTEPS" --json |
          /usr/bin/python3 -c 'import json,sys; r=json.load(sys.stdin); print(r["us_per_particle_step"], r["contacts_per_particle"])')
    fi
    echo "$np $l $c $f" | tee -a out/samebed.txt >&2
  done
done
/usr/bin/python3 - out/samebed.txt "$MODE" <<'PY'
import statistics, sys
rows = {}
for line in open(sys.argv[1]):
    np_, l, lc, f, fc = line.split()
    rows.setdefault(int(np_), []).append((float(l), float(lc), float(f), float(fc)))
coupled = sys.argv[2] == "coupled"
last = "fluidbed simulated s per wall hour (median)" if coupled else "contacts/particle LIGGGHTS, fluidbed"
mine = "fluidbed coupled step" if coupled else "fluidbed"
print("| ranks = threads | LIGGGHTS DEM us/p-step (all) | %s us/p-step (all) | LIGGGHTS / fluidbed (median of pairs) | %s |" % (mine, last))
print("|---|---|---|---|---|")
for np_, rs in sorted(rows.items()):
    tail = "%.1f" % statistics.median(r[3] for r in rs) if coupled else \
        "%.2f, %.2f" % (statistics.median(r[1] for r in rs), statistics.median(r[3] for r in rs))
    print("| %d | %s | %s | %.2f | %s |" % (np_, " ".join("%.4f" % r[0] for r in rs), " ".join("%.4f" % r[2] for r in rs),
          statistics.median(r[0] / r[2] for r in rs), tail))
PY
