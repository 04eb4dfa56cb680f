#!/usr/bin/env python3
"""The size rules outside test/: no source file over 500 lines, no function over 60.

A function is a line that opens a body with `(...) ... {` (not a control statement, a
lambda, a class or a namespace) and ends at the `}` of the same indentation. Prints each
breach as file:line and exits 1 if there is one.
"""
import re
import subprocess
import sys

MAX_FILE_LINES = 500
MAX_FUNCTION_LINES = 60
CONTROL = re.compile(r"^\s*(if|for|while|switch|else|do|try|catch|namespace|struct|class|enum|union|extern)\b")
OPENS = re.compile(r"\)\s*(const)?\s*(noexcept)?\s*(override|final)?\s*(->\s*[\w:<>, ]+)?\s*\{\s*$")


def functions(lines):
    """(first line, length) of each function body."""
    out = []
    for i, line in enumerate(lines):
        if not OPENS.search(line) or CONTROL.match(line) or "](" in line or "[&" in line or "[=" in line:
            continue
        if line.lstrip().startswith(("}", ":", ",")) or "=" in line.split("(")[0]:
            continue
        indent = len(line) - len(line.lstrip())
        # A signature may span lines: the body ends at the first `}` of this indentation.
        start = i
        while start > 0 and not lines[start - 1].strip().endswith((";", "{", "}")) and lines[start - 1].strip() and \
                not lines[start - 1].lstrip().startswith(("//", "#")):
            start -= 1
        indent = len(lines[start]) - len(lines[start].lstrip())
        for j in range(i + 1, len(lines)):
            if lines[j].startswith(" " * indent + "}") and (len(lines[j]) - len(lines[j].lstrip())) == indent:
                out.append((start + 1, j - start + 1))
                break
    return out


def main():
    files = subprocess.run(["git", "ls-files", "*.cpp", "*.hpp"], capture_output=True, text=True,
                           check=True).stdout.split()
    bad = 0
    for f in files:
        if f.startswith("test/"):
            continue
        lines = open(f, encoding="utf-8").read().split("\n")
        if len(lines) - 1 > MAX_FILE_LINES:
            print(f"{f}: {len(lines) - 1} lines (at most {MAX_FILE_LINES})")
            bad += 1
        for first, length in functions(lines):
            if length > MAX_FUNCTION_LINES:
                print(f"{f}:{first}: a function of {length} lines (at most {MAX_FUNCTION_LINES})")
                bad += 1
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
