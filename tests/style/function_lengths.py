#!/usr/bin/env python3
"""The functions of the project's C++ files longer than a limit (default 80 lines), longest first.

    function_lengths.py SOURCE_DIR [LIMIT]

A function is a brace block at namespace or class level whose head has a parameter list; its
length runs from the head's first line to the closing brace. Lambdas and local classes count
toward the function around them. Exits 1 when there is one over the limit."""
import pathlib
import re
import sys

FOLDERS = ["core", "app", "cli", "viewer", "python", "tests", "benchmarks", "fuzz", "examples"]
CONTROL = re.compile(r"^\s*(if|for|while|switch|catch|do|else|try)\b")


def strip(text):
    """The text with comments, strings and character literals blanked (newlines kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i)); i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j])); i = j
        elif text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j])); i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (j + 1 - i)); i = j + 1
        else:
            out.append(c); i += 1
    return "".join(out)


def functions(text):
    """(name, first line, line count) of each function body in one file's text."""
    code = strip(text)
    found, stack, head_start = [], [], 0  # stack: (kind, start line, name)
    for i, c in enumerate(code):
        if c in ";}" or (c == "{" and False):
            pass
        if c == "{":
            head = code[head_start:i]
            inside_function = any(kind == "function" for kind, _, _ in stack)
            kind = "block"
            if not inside_function and "(" in head and ")" in head and not CONTROL.match(head.strip() and head.strip().splitlines()[-1]):
                name = re.findall(r"([~\w:]+)\s*\(", head)
                if name and not re.search(r"\b(namespace|class|struct|enum|union)\b", head.split("(")[0]):
                    kind = "function"
                    start = code.count("\n", 0, head_start + len(head) - len(head.lstrip())) + 1
                    stack.append((kind, start, name[0]))
                    head_start = i + 1
                    continue
            stack.append((kind, 0, ""))
            head_start = i + 1
        elif c == "}":
            if stack:
                kind, start, name = stack.pop()
                if kind == "function":
                    found.append((name, start, code.count("\n", 0, i) + 1 - start + 1))
            head_start = i + 1
        elif c == ";" or (c == ":" and code[i - 1] != ":" and code[i + 1 : i + 2] != ":" and re.search(r"\b(public|private|protected)\s*$", code[head_start:i])):
            head_start = i + 1
    return found


def main():
    root = pathlib.Path(sys.argv[1])
    limit = int(sys.argv[2]) if len(sys.argv) > 2 else 80
    long_ones = []
    for folder in FOLDERS:
        for path in sorted((root / folder).rglob("*")):
            if path.suffix not in (".cpp", ".hpp") or "corpus" in path.parts or "regressions" in path.parts:
                continue
            for name, start, lines in functions(path.read_text(errors="replace")):
                if lines > limit:
                    long_ones.append((lines, f"{path.relative_to(root)}:{start}", name))
    for lines, where, name in sorted(long_ones, reverse=True):
        print(f"{where}: {name} is {lines} lines (limit {limit})")
    if long_ones:
        print(f"{len(long_ones)} functions over {limit} lines: split them into steps with names of their own")
        return 1
    print(f"no function over {limit} lines")
    return 0


if __name__ == "__main__":
    sys.exit(main())
