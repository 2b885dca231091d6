#!/usr/bin/python3
"""Every document a tracked file cites must be in the repository.

A clone has nothing beside the checkout, so a citation of a file outside it (the old
"../shared" reference folder) or of a file that is not tracked is a broken reference.
Checked in every tracked text file:

1. no reference to a folder named "shared" next to or above the checkout (`../shared`,
   `shared/...`);
2. every repository path to a .md, .json, .py or .sh file (a token whose first folder is a
   top-level folder of the repository, such as `docs/closures.md` or
   `cases/mema2020/README.md`, or one that starts with `./`) is a tracked file;
3. every bare document name (`closures.md`, no "/") resolves: a tracked file of that name
   beside the citing file or at the root, or exactly one tracked file of that name.

Not checked: URLs, absolute paths, names with placeholders (`<name>.json`, `$OUT/x.json`,
`OUT/table.md`), relative paths that do not start at a top-level folder (the scratch files that
tests write, `sub/a.json`; but the name of such a .md file must resolve as a bare name), bare
.json/.py/.sh names and .json/.py/.sh names in C++ string literals (test scratch files), and the
names of the files a run writes (OUTPUT_NAMES).

Usage: check_citations.py [SOURCE_DIR]     exit 0 when every citation resolves, 1 otherwise
"""
import os
import posixpath
import re
import subprocess
import sys

# Files that fluidbed writes (results folders, sweep folders, caches), cited by name in the docs.
OUTPUT_NAMES = {
    "summary.json", "manifest.json", "case.json", "compare.json", "table.md", "sweep.json",
    "bed.json", "window.json", "settle.json", "progress.json", "accuracy.json", "accuracy.md",
}

# "shared/" as a folder name (not "std::shared_ptr", not "shared_lib/"), split so that this file
# does not match itself.
SHARED = re.compile(r"(?<![\w-])" + "sha" + r"red/|\.\./" + "sha" + r"red\b")
PATH = re.compile(r"(?<![\w.<>${}*~@%+=-])((?:\.{1,2}/)*[\w][\w.+-]*(?:/[\w.+-]+)*\.(?:md|json|py|sh))(?![\w/-])")


def tracked_files(root):
    out = subprocess.run(["git", "-C", root, "ls-files", "-z"], check=True, capture_output=True).stdout
    return [p for p in out.decode().split("\0") if p]


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", ".."))
    files = tracked_files(root)
    tracked = set(files)
    by_name = {}
    for f in files:
        by_name.setdefault(posixpath.basename(f), []).append(f)
    self_path = posixpath.relpath(os.path.realpath(__file__), os.path.realpath(root)).replace(os.sep, "/")

    top_dirs = {f.split("/")[0] for f in files if "/" in f}

    def resolves(token, citing):
        beside = posixpath.normpath(posixpath.join(posixpath.dirname(citing), token))
        if "/" not in token:
            if not token.endswith(".md") or token in OUTPUT_NAMES:
                return True  # bare .json/.py/.sh: scratch files of tests, outputs
            return token in tracked or beside in tracked or len(by_name.get(token, [])) == 1
        first = token.split("/")[0]
        if first == ".":
            return posixpath.normpath(token) in tracked or beside in tracked
        if first not in top_dirs:
            if beside in tracked:
                return True
            if token.endswith(".md") and not token.startswith("/"):
                return resolves(posixpath.basename(token), citing)  # reference/x.md: x.md must resolve
            return True  # not a repository path (absolute, a scratch folder of a test)
        return posixpath.normpath(token) in tracked

    problems = []
    for f in files:
        if f == self_path:
            continue
        path = os.path.join(root, f)
        if not os.path.isfile(path) or os.path.islink(path):
            continue
        try:
            with open(path, encoding="utf-8") as fh:
                text = fh.read()
        except (UnicodeDecodeError, OSError):
            continue  # binary
        code = f.endswith((".cpp", ".hpp", ".h", ".c", ".cc"))
        for n, line in enumerate(text.splitlines(), 1):
            for m in SHARED.finditer(line):
                start = max(line.rfind(c, 0, m.start()) for c in " `'\"(") + 1
                end = min([i for i in (line.find(c, m.end()) for c in " `'\"),;") if i >= 0] or [len(line)])
                problems.append("%s:%d: '%s': a folder outside the repository" % (f, n, line[start:end]))
            for m in PATH.finditer(line):
                token = m.group(1)
                if SHARED.search(token):
                    continue  # reported above
                before = line[:m.start()]
                if code and not token.endswith(".md") and (before.count('"') % 2 == 1 or 'R"(' in before):
                    continue  # a .json/.py/.sh name in a C++ string literal: a test's scratch file
                if "://" in line[max(0, m.start() - 200):m.start()] and re.search(r"https?://\S*$", line[:m.start()]):
                    continue  # part of a URL
                if not resolves(token, f):
                    why = "ambiguous: " + ", ".join(by_name[token]) if "/" not in token and len(by_name.get(token, [])) > 1 else "not a tracked file"
                    problems.append("%s:%d: '%s': %s" % (f, n, token, why))
    for p in problems:
        print(p)
    print("check_citations: %d broken citation%s in %d tracked files" % (len(problems), "" if len(problems) == 1 else "s", len(files)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
