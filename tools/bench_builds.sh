#!/bin/bash
# Two builds of fluidbed side by side: `fluidbed bench coupled` from one developed state, the
# builds interleaved PASSES times per thread count, each stage's median per build and the ratio of
# the whole step (docs/performance.md). Run it on a quiet machine (other runs paused, e.g. kill
# -STOP); the load average of every timing is printed.
#
#   CASE=cases/mema2020/ar1.json FROM=RUN_DIR SET="/fluid/inlet/u_over_umf=2.9" STEPS=100 PASSES=3 \
#     THREADS="1 2" tools/bench_builds.sh OLD_FLUIDBED NEW_FLUIDBED
set -euo pipefail
OLD=${1:?the old fluidbed executable}
NEW=${2:?the new fluidbed executable}
: "${CASE:?CASE=the case file}" "${FROM:?FROM=a run folder with a developed (bubbling) checkpoint}"
STEPS=${STEPS:-100}
PASSES=${PASSES:-3}
THREADS=${THREADS:-"1 2"}
SETS=()
for s in ${SET:-}; do SETS+=(--set "$s"); done
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
for pass in $(seq "$PASSES"); do
  for t in $THREADS; do
    for build in old new; do
      exe=$OLD
      [ "$build" = new ] && exe=$NEW
      "$exe" bench coupled "$CASE" --from "$FROM" "${SETS[@]}" --steps "$STEPS" --threads "$t" --json \
        > "$OUT/$pass.$t.$build.json"
    done
  done
done
/usr/bin/python3 - "$OUT" "$PASSES" "$THREADS" <<'PY'
import json, statistics, sys
out, passes, threads = sys.argv[1], int(sys.argv[2]), sys.argv[3].split()
def rows(d):
    r = {"total": d["us_per_coupling_step"]}
    for stage, us in d["stages"].items():
        r[stage] = us
        for part, v in d["parts"].get(stage, {}).items():
            r[stage + "/" + part] = v
    return r
for t in threads:
    runs = {b: [json.load(open("%s/%d.%s.%s.json" % (out, p, t, b))) for p in range(1, passes + 1)] for b in ("old", "new")}
    loads = [x for b in runs for d in runs[b] for x in (d["load_average_start"][0], d["load_average_end"][0])]
    print("threads %s: %d passes of %d coupling steps, %d particles, load average %.2f-%.2f"
          % (t, passes, runs["old"][0]["steps"], runs["old"][0]["particles"], min(loads), max(loads)))
    print("  %-26s %12s %12s %8s   (us per coupling step, medians; ranges in brackets)" % ("stage", "old", "new", "new/old"))
    keys = list(rows(runs["old"][0]).keys())
    for k in keys:
        a = [rows(d)[k] for d in runs["old"]]
        b = [rows(d).get(k, float("nan")) for d in runs["new"]]
        ma, mb = statistics.median(a), statistics.median(b)
        print("  %-26s %12.1f %12.1f %8.3f   [%.0f-%.0f | %.0f-%.0f]" % (k, ma, mb, mb / ma if ma else float("nan"), min(a), max(a), min(b), max(b)))
    sa = statistics.median(d["simulated_s_per_wall_hour"] for d in runs["old"])
    sb = statistics.median(d["simulated_s_per_wall_hour"] for d in runs["new"])
    print("  simulated s per wall hour: old %.2f, new %.2f (x %.3f)" % (sa, sb, sb / sa))
PY
