#!/bin/bash
# What an overlay (a preset such as cases/presets/fast.json) buys in speed: `fluidbed bench coupled`
# from one developed state with and without it, interleaved, PASSES times per thread count, and the
# ratio of the simulated seconds per wall hour (docs/accuracy.md, The fast preset). Run it on a
# quiet machine (other runs paused, e.g. kill -STOP); each line gives the load average.
#
#   CASE=cases/mema2020/ar1.json FROM=RUN_DIR OVERLAY=cases/presets/fast.json \
#     SET="/fluid/inlet/u_over_umf=2.9" STEPS=100 PASSES=2 THREADS="1 2" tools/bench_overlay.sh [BUILD_DIR]
set -euo pipefail
BUILD=${1:-build}
: "${CASE:?CASE=the case file}" "${FROM:?FROM=a run folder with a developed (bubbling) checkpoint}"
OVERLAY=${OVERLAY:-cases/presets/fast.json}
STEPS=${STEPS:-100}
PASSES=${PASSES:-2}
THREADS=${THREADS:-"1 2"}
SETS=()
for s in ${SET:-}; do SETS+=(--set "$s"); done
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
for pass in $(seq "$PASSES"); do
  for t in $THREADS; do
    for with in without with; do
      extra=()
      [ "$with" = with ] && extra=(--overlay "$OVERLAY")
      "$BUILD/fluidbed" bench coupled "$CASE" --from "$FROM" "${SETS[@]}" "${extra[@]}" --steps "$STEPS" \
        --threads "$t" --json > "$OUT/$pass.$t.$with.json"
    done
  done
done
/usr/bin/python3 - "$OUT" "$PASSES" "$THREADS" "$OVERLAY" <<'EOF'
import json, statistics, sys
out, passes, threads, overlay = sys.argv[1], int(sys.argv[2]), sys.argv[3].split(), sys.argv[4]
for t in threads:
    ratios = []
    for p in range(1, passes + 1):
        a = json.load(open("%s/%d.%s.without.json" % (out, p, t)))
        b = json.load(open("%s/%d.%s.with.json" % (out, p, t)))
        ra, rb = a["simulated_s_per_wall_hour"], b["simulated_s_per_wall_hour"]
        ratios.append(rb / ra)
        print("threads %s pass %d: without %.2f, with %s %.2f simulated s per wall hour (x %.2f); load %.2f-%.2f"
              % (t, p, ra, overlay, rb, rb / ra, a["load_average_start"][0], b["load_average_end"][0]))
    print("threads %s: speed-up x %.2f (median of %d passes)" % (t, statistics.median(ratios), passes))
EOF
