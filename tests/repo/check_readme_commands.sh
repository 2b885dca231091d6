#!/usr/bin/env bash
# The README's quick-start commands must run exactly as written on a fresh clone: each script it
# names in its first code block must exist and be executable in git (mode 100755), since a clone
# takes the mode from the index, not from the working copy.
# Usage: check_readme_commands.sh SOURCE_DIR
set -euo pipefail
cd "${1:?usage: check_readme_commands.sh SOURCE_DIR}"
git rev-parse --is-inside-work-tree >/dev/null 2>&1 || { echo "not a git checkout: cannot read the index modes" >&2; exit 1; }

# The commands: lines of the first ``` block after the "## Quick start" heading, first word only.
mapfile -t commands < <(awk '/^## Quick start/ {q = 1} q && /^```/ {n++; if (n == 2) exit; next} q && n == 1 && NF {print $1}' README.md)
if [[ ${#commands[@]} -lt 2 ]]; then
  echo "README.md: expected the two quick-start commands in the first code block after '## Quick start', found ${#commands[@]}" >&2
  exit 1
fi
failed=0
for cmd in "${commands[@]}"; do
  mode=$(git ls-files -s -- "$cmd" | awk '{print $1}')
  if [[ "$mode" != 100755 ]]; then
    echo "README.md names $cmd: git mode ${mode:-'(not tracked)'}, needs 100755 (git update-index --chmod=+x $cmd)" >&2
    failed=1
  else
    echo "ok: $cmd (100755)"
  fi
done
exit $failed
