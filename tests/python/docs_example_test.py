"""Runs the worked example of docs/python.md (CTest python.docs_example).

Every ```python block runs, in order, in one namespace, from the source tree; the ```text block
that follows a python block (blank lines between allowed) must be exactly what it printed. With
--update the text blocks are rewritten with what the blocks print now.

    docs_example_test.py DOC.md [--update]
"""

import contextlib
import io
import re
import sys

BLOCK = re.compile(r"^```(\w*)\n(.*?)^```\n", re.S | re.M)


def main():
    args = [a for a in sys.argv[1:] if a != "--update"]
    update = "--update" in sys.argv[1:]
    if len(args) != 1:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    try:
        import numpy  # noqa: F401
    except ImportError:
        print("skipped: this python3 has no numpy (Debian: apt-get install python3-numpy)")
        return 77
    path = args[0]
    with open(path) as f:
        text = f.read()
    blocks = list(BLOCK.finditer(text))
    namespace = {"__name__": "__docs_example__"}
    edits, failures, ran = [], 0, 0
    for i, b in enumerate(blocks):
        if b.group(1) != "python":
            continue
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            exec(compile(b.group(2), f"{path} block {i}", "exec"), namespace)
        ran += 1
        nxt = blocks[i + 1] if i + 1 < len(blocks) else None
        between = text[b.end() : nxt.start()] if nxt else ""
        if nxt is None or nxt.group(1) != "text" or between.strip():
            if out.getvalue():
                print(f"{path}: python block {i} prints, but no ```text block follows it")
                failures += 1
            continue
        if nxt.group(2) != out.getvalue():
            if update:
                edits.append((nxt.start(2), nxt.end(2), out.getvalue()))
            else:
                print(f"{path}: the output after python block {i} differs from what it prints:")
                print("--- in the document\n" + nxt.group(2) + "--- printed\n" + out.getvalue())
                failures += 1
    if ran == 0:
        print(f"{path}: no ```python block")
        return 1
    if edits:
        for start, end, new in reversed(edits):
            text = text[:start] + new + text[end:]
        with open(path, "w") as f:
            f.write(text)
        print(f"{path}: {len(edits)} output block(s) rewritten")
    if failures:
        print(f"{failures} block(s) differ; regenerate with: {sys.argv[0]} {path} --update")
        return 1
    print(f"{path}: {ran} python block(s) ran, every output as documented")
    return 0


if __name__ == "__main__":
    sys.exit(main())
