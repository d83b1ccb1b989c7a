#!/usr/bin/env python3
"""The longest functions in host/: lines from a function's opening brace to its closing one.

  tools/function_lengths.py                      the longest ten (--top N)
  tools/function_lengths.py --check LIST         ... and fail on any function over the limit (80)
                                                 not in LIST, or longer than its ceiling there
  tools/function_lengths.py --check LIST --update  lower LIST's ceilings to today's lengths and
                                                 drop the functions now within the limit (never
                                                 adds or raises one)

LIST (tests/support/long_functions.txt): "<file> <function> <ceiling>" a line, '#' comments.
A ratchet: a listed function may shrink, never grow, and a new one over the limit is refused, so
the list can only get shorter. A brace scanner, not a parser: comments, strings and character
literals are blanked first; a block is a function when the text before its '{' ends in ')'
(const, noexcept, override, a trailing return type) and is no if/for/while/switch/catch; a
lambda or a local class inside a function counts as part of it."""
import argparse
import glob
import os
import re
import sys

LIMIT = 80
KEYWORDS = {"if", "for", "while", "switch", "catch", "return", "sizeof", "decltype", "alignof"}
TAIL = re.compile(r"\)\s*(?:const\s*|noexcept\s*|override\s*|final\s*|mutable\s*|"
                  r"->\s*[\w:<>,\s*&]+?\s*)*$")
NAME = re.compile(r"((?:[\w~]+\s*::\s*)*(?:operator\s*[^\s(]+|[\w~]+))\s*\(")


def blank(src):
    """src with comments, strings and character literals blanked, its lines kept."""
    keep_lines = lambda m: "\n" * m.group(0).count("\n")
    src = re.sub(r'R"([^(\s]*)\((.*?)\)\1"', lambda m: '""' + keep_lines(m), src, flags=re.S)
    src = re.sub(r"//[^\n]*|/\*.*?\*/|\"(?:\\.|[^\"\\\n])*\"|'(?:\\.|[^'\\\n])*'",
                 lambda m: keep_lines(m) if m.group(0).startswith("/") else '""', src, flags=re.S)
    return src


def function_name(head):
    """The name in a function's head (the text before its '{'), or None when it is no function."""
    head = " ".join(head.split())
    head = re.sub(r"^\s*(?:#[^\n]*)?", "", head)
    if not TAIL.search(head):
        return None
    first = re.match(r"\s*(\w+)", head)
    if first and first.group(1) in KEYWORDS:
        return None
    for m in NAME.finditer(head):
        name = re.sub(r"\s+", "", m.group(1))
        if name.split("::")[-1] not in KEYWORDS:
            return name
    return None


def functions(path):
    """(length in lines, file, first line, name) of each outermost function in path."""
    src = blank(open(path, encoding="utf-8").read())
    found = []
    stack = []  # (line of '{', name when it opens a function)
    inside = 0  # open function bodies
    line = 1
    head_start = 0
    for i, ch in enumerate(src):
        if ch == "\n":
            line += 1
        elif ch == "{":
            name = function_name(src[head_start:i]) if inside == 0 else None
            stack.append((line, name))
            if name:
                inside += 1
            head_start = i + 1
        elif ch == "}":
            if stack:
                start, name = stack.pop()
                if name:
                    inside -= 1
                    found.append((line - start + 1, path, start, name))
            head_start = i + 1
        elif ch == ";":
            head_start = i + 1
        elif ch == "#" and (i == 0 or src[i - 1] == "\n"):
            head_start = src.find("\n", i) + 1 or len(src)  # a preprocessor line is no head
    return found


def scan(root):
    paths = sorted(glob.glob(os.path.join(root, "host", "**", "*.[ch]pp"), recursive=True))
    found = []
    for p in paths:
        for n, f, start, name in functions(p):
            found.append((n, os.path.relpath(f, root), start, name))
    return sorted(found, key=lambda r: (-r[0], r[1], r[2]))


def read_list(path):
    ceilings = {}
    for k, raw in enumerate(open(path, encoding="utf-8"), 1):
        text = raw.split("#", 1)[0].split()
        if not text:
            continue
        if len(text) != 3 or not text[2].isdigit():
            sys.exit("%s:%d: expected '<file> <function> <ceiling>'" % (path, k))
        ceilings[(text[0], text[1])] = int(text[2])
    return ceilings


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--root", default=os.path.join(os.path.dirname(__file__), ".."),
                   help="the checkout (default: this script's)")
    p.add_argument("--top", type=int, default=10)
    p.add_argument("--check", metavar="LIST", help="the allow list (ceilings)")
    p.add_argument("--update", action="store_true", help="with --check: lower LIST's ceilings")
    a = p.parse_args()
    found = scan(a.root)
    over = [r for r in found if r[0] > LIMIT]
    print("the %d longest functions in host/ (lines, brace to brace; limit %d, %d over it):"
          % (a.top, LIMIT, len(over)))
    for n, f, start, name in found[: a.top]:
        print("  %4d  %s:%d  %s" % (n, f, start, name))
    if not a.check:
        return 0
    ceilings = read_list(a.check)
    # Two functions of one name in one file (overloads) share an entry: the longer one counts.
    longest = {}
    for n, f, start, name in over:
        key = (f, name)
        if key not in longest or n > longest[key][0]:
            longest[key] = (n, start)
    if a.update:
        kept = {k: min(c, longest[k][0]) for k, c in ceilings.items() if k in longest}
        with open(a.check, encoding="utf-8") as f:
            header = [l for l in f if l.startswith("#")]
        with open(a.check, "w", encoding="utf-8") as f:
            f.writelines(header)
            for (file, name), c in sorted(kept.items(), key=lambda kv: (-kv[1], kv[0])):
                f.write("%s %s %d\n" % (file, name, c))
        print("%s: %d entries (was %d)" % (a.check, len(kept), len(ceilings)))
        ceilings = kept
    errors = []
    for (f, name), (n, start) in sorted(longest.items()):
        if (f, name) not in ceilings:
            errors.append("%s:%d: %s is %d lines, over the limit of %d: split it (compute, then "
                          "render)" % (f, start, name, n, LIMIT))
        elif n > ceilings[(f, name)]:
            errors.append("%s:%d: %s is %d lines, longer than its ceiling of %d in %s: shrink it"
                          % (f, start, name, n, ceilings[(f, name)], a.check))
    for (f, name), c in sorted(ceilings.items()):
        n = longest.get((f, name), (0, 0))[0]
        if n < c:
            errors.append("%s: %s %s is %s now, below its ceiling of %d: lower the ceiling "
                          "(tools/function_lengths.py --check %s --update)"
                          % (a.check, f, name, "%d lines" % n if n else "within the limit", c,
                             a.check))
    sys.stdout.flush()
    for e in errors:
        print(e, file=sys.stderr)
    print("%d functions over %d lines, %d listed in %s; %d problem(s)"
          % (len(longest), LIMIT, len(ceilings), a.check, len(errors)))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
