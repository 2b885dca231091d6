#!/usr/bin/env bash
# Second quick-start command: set up, build (Release, build/), run the default test suite.
# Long validation runs carry the ctest label "long" and are excluded here (run them with
# `ctest --test-dir build -L long`), and so is the real-Slurm test (label "slurm": it starts
# munged, slurmctld and slurmd as root; .ci/run runs it after this suite).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
ctest --test-dir build -LE "long|slurm" --output-on-failure -j"$(nproc)"
