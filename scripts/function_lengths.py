#!/usr/bin/env python3
"""Lists the functions of the product's folders over a number of lines.

The project's rule (issue 17): no function over 80 lines outside tests/ and
experiments/. A function here runs from a signature at column 0 to the
first '}' at column 0 (clang-format's layout), so a method defined inside a
class body is not counted.

  scripts/function_lengths.py [--max=80] [ROOT]
Prints "lines file:line name" for each longer one, longest first, and exits
1 when there is any.
"""
import os
import re
import sys

FOLDERS = ["core", "features", "solvers", "apps", "plot"]


def long_functions(root, limit):
    found = []
    for folder in FOLDERS:
        for path, _, files in os.walk(os.path.join(root, folder)):
            for name in files:
                if not name.endswith(".cc"):
                    continue
                file_path = os.path.join(path, name)
                lines = open(file_path).read().split("\n")
                i = 0
                while i < len(lines):
                    line = lines[i]
                    starts = (line and not line[0].isspace() and "(" in line and
                              not line.startswith(("//", "#", "}", "namespace",
                                                   "using", "static_assert")) and
                              not line.rstrip().endswith(";"))
                    if not starts:
                        i += 1
                        continue
                    j = i
                    while (j < len(lines) and "{" not in lines[j] and
                           not lines[j].rstrip().endswith(";")):
                        j += 1
                    if j >= len(lines) or "{" not in lines[j]:
                        i += 1
                        continue
                    if lines[j].rstrip().endswith("}"):  # a one-line body
                        i = j + 1
                        continue
                    k = j + 1
                    while k < len(lines) and not lines[k].startswith("}"):
                        k += 1
                    length = k - i + 1
                    match = re.search(r"([\w:~]+)\s*\(", line)
                    if length > limit:
                        found.append((length, os.path.relpath(file_path, root),
                                      i + 1, match.group(1) if match else line))
                    i = k + 1
    return sorted(found, reverse=True)


def main():
    limit, root = 80, "."
    for arg in sys.argv[1:]:
        if arg.startswith("--max="):
            limit = int(arg[len("--max="):])
        else:
            root = arg
    found = long_functions(root, limit)
    for length, path, line, name in found:
        print("%d %s:%d %s" % (length, path, line, name))
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
