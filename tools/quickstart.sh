#!/usr/bin/env bash
# The README's first command. On a fresh Debian 12 machine: installs what is missing
# (tools/setup.sh), configures and builds fluidbed (Release, into build/), runs the demo
# (cases/demo/demo.json: 2000 spheres fluidised in a pseudo-2D column) and plots it.
#
# Usage: tools/quickstart.sh [--threads N]
#   FLUIDBED_BUILD_DIR  build folder (default: build/ in the source tree)
#   FLUIDBED_DEMO_OUT   results folder of the demo (default: runs/demo in the source tree)
#
# Running it again reuses what is there: a finished demo is only plotted again, a stopped one is
# resumed from its last checkpoint.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FLUIDBED_BUILD_DIR:-$root/build}"
out="${FLUIDBED_DEMO_OUT:-$root/runs/demo}"
threads=()
case "${1:-}" in
  "") ;;
  --threads)
    [[ $# -eq 2 && "$2" =~ ^[1-9][0-9]*$ ]] || { echo "error: quickstart: --threads needs a whole number >= 1" >&2; exit 2; }
    threads=(--threads "$2") ;;
  *) echo "error: quickstart: unknown argument '$1'; usage: tools/quickstart.sh [--threads N]" >&2; exit 2 ;;
esac

step() { printf '\n== %s\n' "$*" >&2; }

step "1/4 packages (tools/setup.sh)"
"$root/tools/setup.sh"

step "2/4 build (Release, $build)"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >&2
cmake --build "$build" -j"$(nproc)" --target fluidbed fluidbed_standard_plugins >&2
fluidbed="$build/fluidbed"

step "3/4 demo run (cases/demo/demo.json -> $out)"
status=""
if [[ -f "$out/summary.json" ]]; then
  status="$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1])).get("status", ""))' "$out/summary.json" 2>/dev/null || true)"
fi
if [[ "$status" == "finished" ]]; then
  echo "the demo already ran ($out); remove that folder to run it again" >&2
elif [[ -f "$out/checkpoint.h5" ]]; then
  echo "continuing the stopped demo from its last checkpoint" >&2
  "$fluidbed" run --resume "$out" "${threads[@]}"
else
  if [[ -e "$out" ]]; then
    rm -rf "$out.previous"
    mv "$out" "$out.previous"
    echo "moved an incomplete $out (no checkpoint) to $out.previous" >&2
  fi
  mkdir -p "$(dirname "$out")"
  "$fluidbed" run "$root/cases/demo/demo.json" --out "$out" "${threads[@]}"
fi

step "4/4 plots (tools/plots/plot_run.py)"
/usr/bin/python3 "$root/tools/plots/plot_run.py" "$out" --out "$out/plots" >/dev/null
"$fluidbed" mixing "$out" >/dev/null  # the offline analysis reads the results back (a check of results.h5)
summary="$(/usr/bin/python3 - "$out" <<'EOF'
import json, math, os, sys
s = json.load(open(os.path.join(sys.argv[1], "summary.json")))
c = json.load(open(os.path.join(sys.argv[1], "case.json")))
g = math.sqrt(sum(v * v for v in c["gravity"]))
weight = s["total_particle_mass_kg"] * g / (c["domain"]["size"][0] * c["domain"]["size"][1])  # M g / A [Pa]
t95, dp = s.get("t95_s"), s.get("mean_pressure_drop_pa")
print("simulated %.3g s in %.0f s wall; mixing entropy %.3f at the end, t95 %s; pressure drop %s against M g/A = %.0f Pa"
      % (s["simulated_time_s"], s["wall_time_s"], s["mixing_entropy_final"],
         ("%.2f s" % t95) if t95 is not None else "not reached", ("%.0f Pa" % dp) if dp is not None else "n/a", weight))
EOF
)"
cat <<EOF

fluidbed demo: $summary
  plot:     $out/plots/overview.png   (mixing entropy against time, side views)
  also:     $out/plots/mixing_entropy.png, side_view.png, void_fraction.png
  results:  $out   (results.h5 for h5py, particles.xdmf and fluid.xdmf for ParaView; docs/outputs.md)
next: docs/study.md (the paper's study: fluidbed compare cases/mema2020/sweep.json)
EOF
