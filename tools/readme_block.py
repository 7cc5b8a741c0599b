#!/usr/bin/env python3
"""Prints one fenced code block of a Markdown file, so tests run the README's examples as
written (no second copy that can drift).

A block is named by an HTML comment on the line before its opening fence:

    <!-- example: cpp-parametrize -->
    ```cpp
    ...
    ```

Usage: readme_block.py FILE NAME       prints the block's body to stdout
       readme_block.py FILE --list     prints the names, one per line
Exit 0 on success, 1 when NAME is missing, appears twice, or its fence is not closed.
"""
import re
import sys

MARK = re.compile(r"^\s*<!--\s*example:\s*([A-Za-z0-9_.-]+)\s*-->\s*$")


def blocks(path):
    lines = open(path, encoding="utf-8").read().split("\n")
    found = {}
    i = 0
    while i < len(lines):
        m = MARK.match(lines[i])
        if not m:
            i += 1
            continue
        name = m.group(1)
        if i + 1 >= len(lines) or not lines[i + 1].lstrip().startswith("```"):
            sys.exit(f"{path}:{i + 1}: example '{name}' is not followed by a code fence")
        fence = lines[i + 1].lstrip()[:3]
        body = []
        j = i + 2
        while j < len(lines) and not lines[j].lstrip().startswith(fence):
            body.append(lines[j])
            j += 1
        if j >= len(lines):
            sys.exit(f"{path}:{i + 2}: example '{name}': code fence never closed")
        if name in found:
            sys.exit(f"{path}:{i + 1}: example '{name}' appears twice")
        found[name] = "\n".join(body) + "\n"
        i = j + 1
    return found


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    found = blocks(argv[1])
    if argv[2] == "--list":
        print("\n".join(found))
        return 0
    if argv[2] not in found:
        print(f"{argv[1]}: no example named '{argv[2]}'", file=sys.stderr)
        return 1
    sys.stdout.write(found[argv[2]])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
