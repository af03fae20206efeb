#!/usr/bin/env python3
"""Fails when a function in the given C++ files is longer than the limit (issue 25: no function
over 80 lines in src/ or include/). A function's length counts the lines from the first line of
its declarator to its closing brace. Every offender is named with its file, line and length.
Usage: scripts/check-function-length.py [--max N] PATH...   (directories are searched for
*.cpp / *.hpp). Exit code 1 when a function is too long, 0 otherwise."""
import argparse
import os
import re
import sys

CONTROL = {"if", "for", "while", "switch", "catch", "do", "else", "return", "sizeof", "alignof",
           "decltype", "static_assert", "requires"}


def strip(text):
    """The text with comments, string and character literals blanked (newlines kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "R" and text.startswith('R"', i) and (i == 0 or not text[i - 1].isalnum()):
            m = re.match(r'R"([^(]*)\(', text[i:])
            if not m:
                out.append(c)
                i += 1
                continue
            end = text.find(")" + m.group(1) + '"', i)
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            # A digit separator (1'000) is not a character literal.
            if c == "'" and i > 0 and text[i - 1].isalnum() and i + 1 < n and text[i + 1].isalnum():
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (min(j + 1, n) - i))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def is_function_head(head):
    """Whether the text before a '{' (since the last ';', '{' or '}') opens a function body."""
    h = " ".join(head.split())
    if not h or "(" not in h:
        return None
    if re.match(r"^(namespace|class|struct|union|enum)\b", h) or h.startswith("#"):
        return None
    # Drop a constructor's initializer list: the last ')' before ' : ' that follows the
    # parameter list.
    m = re.match(r"^(.*?\))\s*(const|noexcept|override|final|mutable|\s)*(->[^{]*)?(\s*:.*)?$", h)
    if not m:
        return None
    decl = m.group(1)
    # The name before the parameter list.
    depth, k = 0, None
    for idx, ch in enumerate(decl):
        if ch == "(":
            if depth == 0 and k is None:
                k = idx
            depth += 1
        elif ch == ")":
            depth -= 1
    if k is None:
        return None
    before = decl[:k].rstrip()
    name = re.search(r"([A-Za-z_~][\w:~<>]*|operator\s*\S+)$", before)
    if not name:
        return None
    word = name.group(1).split("::")[-1]
    if word in CONTROL or before.endswith("]") or "=" in before.replace("operator=", ""):
        return None
    return name.group(1)


def functions(path):
    text = strip(open(path, encoding="utf-8").read())
    stack = []  # (kind, start line, name)
    head_start = 0
    line_of = []
    ln = 1
    for ch in text:
        line_of.append(ln)
        if ch == "\n":
            ln += 1
    found = []
    for i, ch in enumerate(text):
        if ch in ";{}":
            if ch == "{":
                inside_function = any(kind == "function" for kind, _, _ in stack)
                head = text[head_start:i]
                name = None if inside_function else is_function_head(head)
                if name:
                    first = head_start + len(head) - len(head.lstrip())
                    stack.append(("function", line_of[first], name))
                else:
                    stack.append(("block", 0, None))
            elif ch == "}" and stack:
                kind, start, name = stack.pop()
                if kind == "function":
                    found.append((name, start, line_of[i] - start + 1))
            head_start = i + 1
        elif ch == ":" and text[i - 1 : i + 1] != "::" and text[i : i + 2] != "::":
            # Access specifiers and labels end a head too.
            if re.search(r"\b(public|private|protected)\s*$", text[head_start:i]):
                head_start = i + 1
    return found


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--max", type=int, default=80)
    ap.add_argument("--allow", action="append", default=[],
                    help="FILE:FUNCTION allowed over the limit for now (reported, not failed)")
    ap.add_argument("paths", nargs="+")
    a = ap.parse_args()
    files = []
    for p in a.paths:
        if os.path.isdir(p):
            for root, _, names in os.walk(p):
                files += [os.path.join(root, f) for f in names if f.endswith((".cpp", ".hpp"))]
        else:
            files.append(p)
    bad, allowed = [], []
    for f in sorted(files):
        for name, line, length in functions(f):
            if length > a.max:
                key = f"{os.path.relpath(f)}:{name}"
                if any(key.endswith(x) for x in a.allow):
                    allowed.append((f, line, name, length))
                else:
                    bad.append((f, line, name, length))
    for f, line, name, length in allowed:
        print(f"{f}:{line}: {name} is {length} lines (allowed for now: --allow)")
    for f, line, name, length in bad:
        print(f"{f}:{line}: {name} is {length} lines (at most {a.max})")
    if bad:
        print(f"{len(bad)} function(s) over {a.max} lines: split them")
        return 1
    print(f"function length: every function of {len(files)} files within {a.max} lines")
    return 0


if __name__ == "__main__":
    sys.exit(main())
