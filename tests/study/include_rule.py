#!/usr/bin/env python3
"""The one-way rule of study/ (study/CMakeLists.txt): a folder includes only the folders below it.

Reads every #include line of study/ and fails, naming the file and the line, on an include of a folder
above the file's own, on a path with "../", and on a study header not written from the project root
("study/<folder>/<file>.hpp"). Usage: include_rule.py [SOURCE_DIR] (default: the checkout holding it).
"""
import pathlib
import re
import sys

# bottom first: each folder may include its own and the ones before it
LAYERS = ["common", "campaign", "store", "run", "queue", "cluster", "cli"]
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def problems(root):
    study = root / "study"
    found = []
    for path in sorted(study.rglob("*")):
        if path.suffix not in (".hpp", ".cpp", ".h") or not path.is_file():
            continue
        rel = path.relative_to(study)
        folder = rel.parts[0] if len(rel.parts) > 1 else None
        if folder not in LAYERS:
            found.append(f"study/{rel}: not in one of the folders {', '.join(LAYERS)}")
            continue
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            where = f"study/{rel}:{number}: {m.group(2)}"
            target = m.group(2)
            if "../" in target or target.startswith(".."):
                found.append(f"{where}: a relative path; write it from the project root")
                continue
            if m.group(1) == "<":
                continue
            parts = target.split("/")
            if parts[0] in ("engine", "analysis") or target == "build_info.hpp":
                continue
            if parts[0] != "study" or len(parts) < 3 or parts[1] not in LAYERS:
                found.append(f"{where}: not written as study/<folder>/<file> from the project root")
                continue
            if LAYERS.index(parts[1]) > LAYERS.index(folder):
                found.append(f"{where}: {folder}/ includes {parts[1]}/, a folder above it "
                             f"(the order, bottom first: {' < '.join(LAYERS)})")
    return found


def check(problems_of, broken, kept):
    """Runs a rule of study/ on the checkout named by argv[1] (default: the one holding this file): prints
    each problem and `broken` (with their count), or `kept`; returns the exit code."""
    root = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parents[2]
    found = problems_of(root)
    for line in found:
        print(line)
    if found:
        print(f"{len(found)} {broken}")
        return 1
    print(kept)
    return 0


def main():
    return check(problems, "include(s) break the one-way rule of study/", "study/: every include runs one way")


if __name__ == "__main__":
    sys.exit(main())
