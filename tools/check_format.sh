#!/usr/bin/env bash
# Checks that every tracked C++ file (*.cpp, *.hpp, *.h and the configured *.cpp.in, *.hpp.in, *.h.in)
# is formatted as .clang-format says (clang-format --dry-run --Werror), and prints those that are not.
# Exit status: 0 all formatted, 1 some need formatting, 77 no clang-format (tools/setup.sh installs it).
# Usage: tools/check_format.sh [repository root]     Fix a file: clang-format -i FILE
set -uo pipefail
cd "${1:-$(dirname "$0")/..}" || exit 2

if ! command -v clang-format >/dev/null 2>&1; then
  echo "check_format: clang-format is not installed (tools/setup.sh installs it)" >&2
  exit 77
fi
version=$(clang-format --version | sed -n 's/.*version \([0-9]*\).*/\1/p')
if [[ "$version" != 14 ]]; then
  echo "check_format: warning: clang-format $version; .clang-format is checked with 14 (Debian 12), others may differ" >&2
fi

files=()
while IFS= read -r -d '' f; do
  [[ -f "$f" ]] && files+=("$f")  # skip tracked files deleted in the working tree
done < <(git ls-files -z -- '*.cpp' '*.hpp' '*.h' '*.cpp.in' '*.hpp.in' '*.h.in')

unformatted=()
for f in "${files[@]}"; do
  if ! clang-format --style=file --dry-run --Werror "$f" >/dev/null 2>&1; then
    unformatted+=("$f")
  fi
done

if [[ ${#unformatted[@]} -eq 0 ]]; then
  echo "check_format: all ${#files[@]} C++ files formatted" >&2
  exit 0
fi
printf '%s\n' "${unformatted[@]}"
echo "check_format: ${#unformatted[@]} of ${#files[@]} C++ files need formatting (clang-format -i FILE)" >&2
exit 1
