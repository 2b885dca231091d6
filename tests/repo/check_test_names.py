#!/usr/bin/env python3
"""Every Catch TEST_CASE name in tests/ can be run by ctest: catch_discover_tests passes the name
to CMake as a list element, so a ';' splits it into names that match no test, and that ctest test
"passes" without running anything. Duplicate names within one test file would collide the same way."""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
name = re.compile(r'\bTEST_CASE\(\s*((?:"(?:[^"\\]|\\.)*"\s*)+)', re.S)
problems = []
for f in sorted((root / "tests").rglob("*.cpp")):
    seen = {}
    text = f.read_text(encoding="utf-8")
    for m in name.finditer(text):
        full = "".join(re.findall(r'"((?:[^"\\]|\\.)*)"', m.group(1)))  # adjacent literals joined
        line = text.count("\n", 0, m.start()) + 1
        where = f"{f.relative_to(root)}:{line}"
        if ";" in full:
            problems.append(f"{where}: TEST_CASE name has ';' (ctest would split it and run nothing): {full!r}")
        if full in seen:
            problems.append(f"{where}: TEST_CASE name {full!r} already used at line {seen[full]}")
        seen.setdefault(full, line)
for p in problems:
    print(p)
print(f"check_test_names: {len(problems)} problem(s)")
sys.exit(1 if problems else 0)
