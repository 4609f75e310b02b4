"""Checks the book's internal links: every relative link and every #anchor in the Markdown under
a source directory (docs/src) must resolve to a file in it and, with an anchor, to a heading of
that file, with the ids mdBook gives headings. Links with a scheme (https:, mailto:) are not
checked; a relative link that leaves the source directory is an error, because the rendered
book serves nothing outside it. Code (fenced blocks and inline spans) is not read.

    python docs/check_links.py docs/src      # exit status 1 and one line per broken link

Standard library only."""

import os
import re
import sys
from urllib.parse import unquote

FENCE = re.compile(r"^(```|~~~)")
INLINE_CODE = re.compile(r"(`+)(?:(?!\1).)+?\1")
# [text](target "title") and ![alt](target); the target has no spaces or is in <...>.
MD_LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*(<[^>]*>|[^)\s]+)(?:\s+\"[^\"]*\")?\s*\)")
HTML_LINK = re.compile(r"""<(?:a|img)\b[^>]*?\b(?:href|src)\s*=\s*["']([^"']+)["']""", re.I)
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
EXPLICIT_ID = re.compile(r"\s*\{#([^}\s]+)[^}]*\}\s*$")


def strip_code(lines):
    """The lines with fenced code blocks blanked and inline code spans removed."""
    out, fenced = [], None
    for line in lines:
        m = FENCE.match(line.lstrip())
        if fenced:
            if m and m.group(1) == fenced:
                fenced = None
            out.append("")
            continue
        if m:
            fenced = m.group(1)
            out.append("")
            continue
        out.append(line)
    return out


def heading_text(raw):
    """What a heading renders as text: inline code kept, links reduced to their text, emphasis
    and HTML tags dropped."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", raw)
    text = re.sub(r"<[^>]+>", "", text)
    return text.replace("`", "").replace("*", "")


def normalize_id(text):
    """mdBook's id of a heading: lower case, alphanumerics, '-' and '_' kept, whitespace turned
    into '-', everything else dropped."""
    out = []
    for c in text.strip().lower():
        if c.isalnum() or c in "-_":
            out.append(c)
        elif c.isspace():
            out.append("-")
    return "".join(out)


def anchors(path):
    """The ids of a Markdown file's headings, numbered on repeats as mdBook does (x, x-1, x-2)."""
    with open(path, encoding="utf-8") as f:
        lines = strip_code(f.read().splitlines())
    seen, ids = {}, set()
    for line in lines:
        m = HEADING.match(line)
        if not m:
            continue
        text = m.group(2)
        explicit = EXPLICIT_ID.search(text)
        if explicit:
            ids.add(explicit.group(1))
            continue
        base = normalize_id(heading_text(text))
        n = seen.get(base, 0)
        seen[base] = n + 1
        ids.add(base if n == 0 else f"{base}-{n}")
    for m in re.finditer(r"""\bid\s*=\s*["']([^"']+)["']""", "\n".join(lines)):
        ids.add(m.group(1))
    return ids


def links(path):
    """(line number, target) of every link in a Markdown file, outside code."""
    with open(path, encoding="utf-8") as f:
        lines = strip_code(f.read().splitlines())
    for number, line in enumerate(lines, 1):
        line = INLINE_CODE.sub("", line)
        for m in MD_LINK.finditer(line):
            yield number, m.group(1).strip("<>")
        for m in HTML_LINK.finditer(line):
            yield number, m.group(1)


def check(root):
    """One message per broken link under `root`, as 'file:line: problem'."""
    root = os.path.realpath(root)
    problems, cache = [], {}
    for directory, _, names in sorted(os.walk(root)):
        for name in sorted(names):
            if not name.endswith(".md"):
                continue
            source = os.path.join(directory, name)
            where = os.path.relpath(source, root)
            for number, target in links(source):
                if re.match(r"^[a-zA-Z][a-zA-Z0-9+.-]*:", target):
                    continue  # https:, mailto:, ...: not the book's
                path, _, anchor = target.partition("#")
                path = unquote(path)
                if path.startswith("/"):
                    problems.append(f"{where}:{number}: '{target}' is an absolute path")
                    continue
                file = os.path.realpath(os.path.join(directory, path)) if path else source
                if os.path.commonpath([root, file]) != root:
                    problems.append(f"{where}:{number}: '{target}' leaves the book's sources")
                    continue
                if not os.path.exists(file):
                    problems.append(f"{where}:{number}: '{target}': no such file")
                    continue
                if anchor:
                    if not file.endswith(".md"):
                        problems.append(f"{where}:{number}: '{target}': an anchor into a file that is not a chapter")
                        continue
                    if file not in cache:
                        cache[file] = anchors(file)
                    if anchor not in cache[file]:
                        problems.append(f"{where}:{number}: '{target}': no heading with id '{anchor}'")
    return problems


def main(argv):
    if len(argv) != 1:
        print("usage: check_links.py SOURCE_DIR", file=sys.stderr)
        return 2
    if not os.path.isdir(argv[0]):
        print(f"check_links.py: {argv[0]}: not a directory", file=sys.stderr)
        return 2
    problems = check(argv[0])
    for p in problems:
        print(p)
    print(f"check_links.py: {len(problems)} broken link(s) under {argv[0]}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
