#!/usr/bin/env bash
# Side by side: the LIGGGHTS anchor (tools/bench/liggghts/, docs/liggghts-reference.md) and
# `fluidbed bench dem` on the same bed problem, interleaved run by run so that both see the same
# machine load. Prints a Markdown table of medians and the LIGGGHTS / fluidbed ratio.
# Usage: tools/bench_liggghts.sh [BUILD_DIR]     (default build/)
#   env: REPS (3)  NSTEPS (10000)  NPS ("1 2": MPI ranks for LIGGGHTS = OpenMP threads for fluidbed)
#        CASES ("dense agitated")  WORK_DIR (LIGGGHTS inputs and logs; default ./liggghts-bench, gitignored)
# Needs liggghts and mpirun (tools/setup.sh --with-bench). LIGGGHTS settles its bed once
# (80,000 steps, as tools/bench/liggghts/run_bench.sh does); fluidbed settles and caches its own once.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${1:-build}
FLUIDBED="$BUILD/fluidbed"
ANCHOR="$ROOT/tools/bench/liggghts"
[ -x "$FLUIDBED" ] || { echo "bench_liggghts: $FLUIDBED not found; build first" >&2; exit 2; }
[ -f "$ANCHOR/in.bench" ] || { echo "bench_liggghts: $ANCHOR/in.bench not found (a complete checkout has it)" >&2; exit 2; }
command -v liggghts >/dev/null && command -v mpirun >/dev/null || {
  echo "bench_liggghts: liggghts and mpirun are needed (tools/setup.sh --with-bench)" >&2; exit 2; }
REPS=${REPS:-3}; NSTEPS=${NSTEPS:-10000}; NPS=${NPS:-"1 2"}; CASES=${CASES:-"dense agitated"}
WORK_DIR=${WORK_DIR:-$PWD/liggghts-bench}
FLUIDBED=$(cd "$(dirname "$FLUIDBED")" && pwd)/$(basename "$FLUIDBED")
mkdir -p "$WORK_DIR/out"
cp "$ANCHOR"/in.* "$WORK_DIR"/
RUNAS=""; [ "$(id -u)" = 0 ] && RUNAS="--allow-run-as-root"
MPIRUN="mpirun $RUNAS --bind-to core"
cd "$WORK_DIR"
if [ ! -f out/settled.restart ]; then
  echo "== LIGGGHTS: settling (80000 steps, 2 ranks)" >&2
  $MPIRUN -np 2 liggghts -in in.settle -var nsettle 80000 -log out/settle.log -screen none
fi
echo "== fluidbed: preparing the sphere bed (untimed)" >&2
"$FLUIDBED" bench dem --shape sphere --state dense --steps 100 --json > /dev/null
RESULTS=out/fluidbed.jsonl
: > "$RESULTS"
: > out/uptime.log
for rep in $(seq 1 "$REPS"); do
  for np in $NPS; do
    for c in $CASES; do
      echo "== rep $rep, $c, $np: LIGGGHTS; $(uptime)" | tee -a out/uptime.log >&2
      $MPIRUN -np "$np" liggghts -in in.bench -var case "$c" -var nsteps "$NSTEPS" -log "out/${c}_np${np}_r${rep}.log" -screen none
      echo "== rep $rep, $c, $np: fluidbed; $(uptime)" | tee -a out/uptime.log >&2
      "$FLUIDBED" bench dem --shape sphere --state "$c" --threads "$np" --steps "$NSTEPS" --json >> "$RESULTS"
    done
  done
done
/usr/bin/python3 - out "$RESULTS" <<'PY'
import glob, json, os, re, statistics, sys
out, results = sys.argv[1], sys.argv[2]
loop = re.compile(r"Loop time of ([\d.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
lig = {}
for f in glob.glob(os.path.join(out, "*_np*_r*.log")):
    m = re.match(r"(\w+)_np(\d+)_r(\d+)\.log", os.path.basename(f))
    if not m:
        continue
    t = steps = 0.0; n = 0
    for mm in loop.finditer(open(f).read()):
        t += float(mm.group(1)); steps += int(mm.group(3)); n = int(mm.group(4))
    if steps:
        lig.setdefault((m.group(1), int(m.group(2))), []).append(t / steps / n * 1e6)
fb = {}
for line in open(results):
    r = json.loads(line)
    fb.setdefault((r["state"], r["threads"]), []).append(r["us_per_particle_step"])
print("| case | ranks = threads | LIGGGHTS median us/p-step (all) | fluidbed median us/p-step (all) | LIGGGHTS / fluidbed |")
print("|---|---|---|---|---|")
for key in sorted(set(lig) | set(fb)):
    l, f = lig.get(key, []), fb.get(key, [])
    ml = statistics.median(l) if l else float("nan"); mf = statistics.median(f) if f else float("nan")
    print("| %s | %d | %.4f (%s) | %.4f (%s) | %.2f |" % (key[0], key[1], ml, " ".join("%.4f" % x for x in l),
          mf, " ".join("%.4f" % x for x in f), ml / mf))
PY
