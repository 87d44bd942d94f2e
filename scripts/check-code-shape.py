#!/usr/bin/env python3
"""Reports functions over MAX_FUNCTION lines and files over MAX_FILE lines
in src/ (issue "one frame, one read": the code should read in pages).
Usage: scripts/check-code-shape.py [root]   Exit 1 when something is over."""
import re
import sys
from pathlib import Path

MAX_FUNCTION = 80
MAX_FILE = 400
# Over the limit on purpose, each with why.
ALLOWED = {
    # The scalar rotation extraction is the reference the eight-lane batch
    # (rotation_batch.cpp) follows operation for operation; split, the two
    # would no longer read side by side, and its inlining into the sweeps'
    # hot loop is what the benchmarks measure.
    ('src/core/rotation_extraction.hpp', 'extractRotation'),
}


def strip(text):
    # Comments, strings and character literals out, line breaks kept.
    pattern = re.compile(r'//[^\n]*|/\*.*?\*/|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\'', re.S)
    return pattern.sub(lambda m: '\n' * m.group(0).count('\n') if m.group(0).startswith('/*') else
                       ('""' if m.group(0).startswith('"') else ("''" if m.group(0).startswith("'") else '')), text)


def functions(text):
    """Yields (first line, line count, name) of each function body outside other functions."""
    stack = []  # kinds of open braces: 'scope' (namespace, class, struct, enum), 'function', 'other'
    line = 1
    start = {}
    for i, ch in enumerate(text):
        if ch == '\n':
            line += 1
        elif ch == '{':
            head = text[max(0, i - 300):i]
            head = head[head.rfind(';') + 1:] if ';' in head else head
            head = head[head.rfind('}') + 1:] if '}' in head else head
            inside_function = 'function' in stack
            if re.search(r'\b(namespace|class|struct|enum|union)\b[^()]*$', head) or head.strip().endswith('='):
                kind = 'scope' if not inside_function else 'other'
            elif not inside_function and re.search(r'\)\s*(const)?\s*(noexcept)?\s*(override)?\s*(->[^{]*)?\s*(:[^{]*)?$', head, re.S):
                kind = 'function'
                name = re.search(r'([\w:~]+)\s*\([^()]*(\([^()]*\)[^()]*)*\)[^()]*$', head, re.S)
                start[len(stack)] = (line, name.group(1) if name else '?')
            else:
                kind = 'other'
            stack.append(kind)
        elif ch == '}' and stack:
            kind = stack.pop()
            if kind == 'function':
                first, name = start[len(stack)]
                yield first, line - first + 1, name


def main():
    root = Path(sys.argv[1] if len(sys.argv) > 1 else '.')
    over = 0
    for path in sorted((root / 'src').rglob('*.[ch]pp')):
        text = path.read_text()
        lines = text.count('\n')
        rel = path.relative_to(root)
        if lines > MAX_FILE:
            print(f'{rel}: {lines} lines (file limit {MAX_FILE})')
            over += 1
        for first, count, name in functions(strip(text)):
            if count > MAX_FUNCTION and (rel.as_posix(), name.split('::')[-1]) not in ALLOWED:
                print(f'{rel}:{first}: {name}: {count} lines (function limit {MAX_FUNCTION})')
                over += 1
    return 1 if over else 0


if __name__ == '__main__':
    sys.exit(main())
