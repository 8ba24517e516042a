#!/usr/bin/env python3
"""Lists C++ functions longer than a limit, and files longer than another.

    python3 scripts/function-lengths.py [--max-function 150] [--max-file 800] [PATH ...]

A function is a brace block opened at namespace or class scope after a parameter list (a
member function defined in its class counts on its own; lambdas count with the function
that holds them). Exits 1 when something is over its limit, so a test can gate on it.
"""
import argparse
import pathlib
import re
import sys


def strip(text):
    """The text with comments, string and character literals blanked (line breaks kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("\n" * text.count("\n", i, j))
            i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append('""' + "\n" * text.count("\n", i, j))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(c + c)
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


SCOPE = re.compile(r"\b(namespace|class|struct|union|enum)\b[^;(){}]*$")
FUNCTION = re.compile(r"\)\s*(const|noexcept|override|final|mutable|->[^{;]*|:[^;{]*|\s)*$", re.S)


def functions(path):
    text = strip(path.read_text(errors="replace"))
    stack, start, results = [], 0, []  # stack: (kind, line, name)
    for i, c in enumerate(text):
        if c in ";{}":
            head = text[start:i]
            start = i + 1
            if c != "{":
                if c == "}" and stack:
                    kind, line, name = stack.pop()
                    if kind == "function":
                        results.append((name, line, text.count("\n", 0, i) + 1))
                continue
            outer = stack[-1][0] if stack else "namespace"
            line = text.count("\n", 0, i) + 1
            if outer not in ("namespace", "class"):
                stack.append(("block", line, ""))
            elif SCOPE.search(head):
                stack.append(("namespace" if "namespace" in head else "class", line, ""))
            elif FUNCTION.search(head) or head.rstrip().endswith(")"):
                name = re.findall(r"([~\w:]+(?:operator\S*)?)\s*\(", head)
                stack.append(("function", line, name[0] if name else "?"))
            else:
                stack.append(("block", line, ""))
    return results


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--max-function", type=int, default=150)
    ap.add_argument("--max-file", type=int, default=800)
    ap.add_argument("paths", nargs="*", default=["src"])
    args = ap.parse_args()
    files = []
    for p in map(pathlib.Path, args.paths):
        files += sorted(p.rglob("*.[ch]pp")) + sorted(p.rglob("*.h")) if p.is_dir() else [p]
    over = 0
    for f in files:
        lines = f.read_text(errors="replace").count("\n")
        if lines > args.max_file:
            print(f"{f}: {lines} lines (file limit {args.max_file})")
            over += 1
        for name, first, last in functions(f):
            if last - first + 1 > args.max_function:
                print(f"{f}:{first}: {name} is {last - first + 1} lines (limit {args.max_function})")
                over += 1
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
