#!/usr/bin/env python3
"""The longest Rust functions under the given directories (default: every crate's src/).

usage: scripts/fn_lengths.py [--top N] [DIR ...]

Counts each `fn` from its signature line to its closing brace, skipping braces inside
strings, raw strings, char literals and comments. Prints `lines  file:line  name`, longest
first. Used by scripts/measure.sh (issue 14: no function over about 150 lines in src/)."""
import re
import sys
from pathlib import Path

FN = re.compile(r"^\s*(?:pub(?:\([^)]*\))?\s+)?(?:const\s+)?(?:async\s+)?(?:unsafe\s+)?fn\s+(\w+)")


def strip(line, state):
    """The line without literals and comments; `state` carries open block comments and
    strings across lines."""
    out = []
    i = 0
    while i < len(line):
        if state["block"]:
            j = line.find("*/", i)
            if j < 0:
                return "".join(out)
            state["block"] = False
            i = j + 2
            continue
        if state["raw"] is not None:
            end = '"' + "#" * state["raw"]
            j = line.find(end, i)
            if j < 0:
                return "".join(out)
            state["raw"] = None
            i = j + len(end)
            continue
        if state["str"]:
            if line[i] == "\\":
                i += 2
                continue
            if line[i] == '"':
                state["str"] = False
            i += 1
            continue
        c = line[i]
        if line.startswith("//", i):
            break
        if line.startswith("/*", i):
            state["block"] = True
            i += 2
            continue
        m = re.match(r'r(#*)"', line[i:])
        if m and (i == 0 or not (line[i - 1].isalnum() or line[i - 1] == "_")):
            state["raw"] = len(m.group(1))
            i += len(m.group(0))
            continue
        if c == '"':
            state["str"] = True
            i += 1
            continue
        m = re.match(r"'(\\.|\\u\{[0-9a-fA-F]+\}|[^\\'])'", line[i:])
        if c == "'" and m:
            i += len(m.group(0))
            continue
        out.append(c)
        i += 1
    return "".join(out)


def functions(path):
    lines = path.read_text(encoding="utf-8").split("\n")
    state = {"block": False, "raw": None, "str": False}
    code = [strip(l, state) for l in lines]
    for start, text in enumerate(code):
        m = FN.match(text)
        if not m:
            continue
        depth, opened = 0, False
        for k in range(start, len(code)):
            for ch in code[k]:
                if ch == "{":
                    depth += 1
                    opened = True
                elif ch == "}":
                    depth -= 1
                elif ch == ";" and not opened and depth == 0:
                    break  # a declaration without a body
            else:
                if opened and depth == 0:
                    yield (k - start + 1, f"{path}:{start + 1}", m.group(1))
                    break
                continue
            break


def main(argv):
    top = 10
    if argv[:1] == ["--top"]:
        top, argv = int(argv[1]), argv[2:]
    dirs = [Path(d) for d in argv] or sorted(Path(".").glob("*/src"))
    found = [f for d in dirs for p in sorted(d.rglob("*.rs")) for f in functions(p)]
    found.sort(key=lambda f: (-f[0], f[1]))
    for n, where, name in found[:top]:
        print(f"{n:5}  {where}  {name}")


if __name__ == "__main__":
    main(sys.argv[1:])
