#!/usr/bin/env python3
"""Only cli/ writes to the user (study/README.md): no file of study/ below cli/ names stdout or stderr.

The folders below cli/ write to the streams of the Console they are given, or to a StatusOutput, or hand
their lines to a callback; cli/ alone chooses stdout or stderr. Reads the code of every file below cli/
(comments and string literals left out) and fails, naming the file and the line, on std::cout, std::cerr,
std::clog, printf, puts, putchar, perror, stdout, stderr, STDOUT_FILENO or STDERR_FILENO.
Usage: output_rule.py [SOURCE_DIR] (default: the checkout holding it).
"""
import pathlib
import re
import sys

from include_rule import check

BELOW_CLI = ["common", "campaign", "store", "run", "queue", "cluster"]
WRITES = re.compile(r"\b(?:std::)?(?:cout|cerr|clog|printf|vprintf|puts|putchar|perror|stdout|stderr|"
                    r"STDOUT_FILENO|STDERR_FILENO)\b")
# a comment, a string or a character literal: what the code says, not what it does
NOT_CODE = re.compile(r'//[^\n]*|/\*.*?\*/|R"(?P<d>[^(\s]*)\(.*?\)(?P=d)"|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\'',
                      re.S)


def code_of(text):
    """The text with comments and literals blanked, newlines kept (so line numbers hold)."""
    return NOT_CODE.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)


def problems(root):
    found = []
    for folder in BELOW_CLI:
        for path in sorted((root / "study" / folder).rglob("*")):
            if path.suffix not in (".hpp", ".cpp", ".h") or not path.is_file():
                continue
            for number, line in enumerate(code_of(path.read_text(encoding="utf-8")).splitlines(), 1):
                for m in WRITES.finditer(line):
                    found.append(f"{path.relative_to(root)}:{number}: {m.group(0)}: only cli/ writes to stdout or "
                                 "stderr (write to the Console or StatusOutput given, or return the text)")
    return found


def main():
    return check(problems, "place(s) below cli/ write to the terminal's streams", "study/: only cli/ names stdout and stderr")


if __name__ == "__main__":
    sys.exit(main())
