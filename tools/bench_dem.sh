#!/usr/bin/env bash
# fluidbed's DEM benchmark on the paper's bed (docs/design.md §4), repeated and summarised.
# Usage: tools/bench_dem.sh [BUILD_DIR]     (default build/)
#   env: REPS (3)  NSTEPS (10000)  THREADS ("1 2")  SHAPES ("sphere ar4")  STATES ("dense agitated")
#        OUT (where the JSON lines go; default bench-dem-<date>.jsonl in the current folder)
# The first run of a shape settles its bed once and caches it (${XDG_CACHE_HOME:-~/.cache}/fluidbed);
# that run is not timed here: every shape is prepared with a short untimed run first.
set -euo pipefail
BUILD=${1:-build}
FLUIDBED="$BUILD/fluidbed"
[ -x "$FLUIDBED" ] || { echo "bench_dem: $FLUIDBED not found; build first (cmake --build $BUILD)" >&2; exit 2; }
REPS=${REPS:-3}; NSTEPS=${NSTEPS:-10000}; THREADS=${THREADS:-"1 2"}
SHAPES=${SHAPES:-"sphere ar4"}; STATES=${STATES:-"dense agitated"}
OUT=${OUT:-bench-dem-$(date +%Y%m%d-%H%M%S).jsonl}
: > "$OUT"
for shape in $SHAPES; do
  echo "== preparing the $shape bed (untimed)" >&2
  "$FLUIDBED" bench dem --shape "$shape" --state dense --steps 100 --json > /dev/null
done
for rep in $(seq 1 "$REPS"); do
  for t in $THREADS; do
    for shape in $SHAPES; do
      for state in $STATES; do
        echo "== rep $rep: $shape $state, $t threads; $(uptime)" >&2
        "$FLUIDBED" bench dem --shape "$shape" --state "$state" --threads "$t" --steps "$NSTEPS" --json | tee -a "$OUT"
      done
    done
  done
done
/usr/bin/python3 - "$OUT" <<'PY'
import json, statistics, sys
rows = {}
for line in open(sys.argv[1]):
    r = json.loads(line)
    rows.setdefault((r["shape"], r["state"], r["threads"]), []).append(r)
print("| shape | state | threads | runs | median us/particle-step | all | contacts/particle | rebuilds |")
print("|---|---|---|---|---|---|---|---|")
for (shape, state, t), rs in sorted(rows.items()):
    us = [r["us_per_particle_step"] for r in rs]
    print("| %s | %s | %d | %d | %.4f | %s | %.2f | %d |" % (shape, state, t, len(rs), statistics.median(us),
          " ".join("%.4f" % u for u in us), statistics.median(r["contacts_per_particle"] for r in rs),
          statistics.median(r["rebuilds"] for r in rs)))
for state in sorted({k[1] for k in rows}):
    for t in sorted({k[2] for k in rows}):
        s, a = rows.get(("sphere", state, t)), rows.get(("ar4", state, t))
        if s and a:
            ms = statistics.median(r["us_per_particle_step"] for r in s)
            ma = statistics.median(r["us_per_particle_step"] for r in a)
            print("ar4 / sphere, %s, %d threads: %.2f" % (state, t, ma / ms))
PY
