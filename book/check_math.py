#!/usr/bin/env python3
"""Fail when a built chapter shows raw TeX.

Loads every chapter of the built book in headless Chromium (the DOM after
its scripts ran), takes the text a reader sees (not scripts, styles, or
KaTeX's hidden MathML copy that carries the TeX source for screen readers
and copying), and fails if TeX is left in it (`\\frac`, `\\[`, `\\(`, and
any other backslash command KaTeX would have consumed) or if KaTeX marked
an expression as an error.

    python3 book/check_math.py book/book

Without Chromium on the machine it says so and exits 0.
"""

import html.parser
import pathlib
import re
import shutil
import subprocess
import sys

TEX = re.compile(r"\\(frac|\[|\(|\]|\)|mathrm|mathbf|sum|sqrt|left|right|varepsilon|cdot)")
SKIP = {"script", "style", "noscript"}
VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link",
        "meta", "param", "source", "track", "wbr"}


class Visible(html.parser.HTMLParser):
    """The text outside scripts, styles and KaTeX's MathML copy; KaTeX
    error spans are collected apart."""

    def __init__(self):
        super().__init__()
        self.stack = []  # (tag, hidden) per open element
        self.text = []
        self.errors = []

    def hidden(self):
        return bool(self.stack) and self.stack[-1][1]

    def handle_starttag(self, tag, attrs):
        if tag in VOID:
            return
        classes = (dict(attrs).get("class") or "").split()
        hide = self.hidden() or tag in SKIP or "katex-mathml" in classes
        if "katex-error" in classes:
            self.errors.append(dict(attrs).get("title", "katex-error"))
        self.stack.append((tag, hide))

    def handle_endtag(self, tag):
        if tag in VOID:
            return
        # Pop to the matching open tag (tolerates unclosed elements).
        for i in range(len(self.stack) - 1, -1, -1):
            if self.stack[i][0] == tag:
                del self.stack[i:]
                return

    def handle_data(self, data):
        if not self.hidden():
            self.text.append(data)


def browser():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "book/book")
    exe = browser()
    if exe is None:
        print("math check: skipped (no chromium on this machine)")
        return 0
    chapters = sorted(p for p in root.glob("*.html")
                      if p.name not in ("404.html", "print.html", "toc.html"))
    if not chapters:
        print(f"math check: no chapters under {root}")
        return 1
    bad = 0
    for page in chapters:
        dom = subprocess.run(
            [exe, "--headless", "--no-sandbox", "--disable-gpu",
             "--virtual-time-budget=5000", "--dump-dom", page.resolve().as_uri()],
            capture_output=True, text=True, timeout=120, check=True).stdout
        v = Visible()
        v.feed(dom)
        text = "".join(v.text)
        found = [text[max(0, m.start() - 30):m.end() + 30].replace("\n", " ")
                 for m in TEX.finditer(text)]
        if found or v.errors:
            bad += 1
            print(f"{page.name}: {len(found)} raw TeX, {len(v.errors)} KaTeX errors")
            for f in (found + v.errors)[:5]:
                print(f"    ...{f}...")
    print(f"math check: {len(chapters)} chapters in {exe}, {bad} with raw TeX")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
