#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Checks the relative links of the project's markdown (ctest docs_links).

Every relative link in README.md, docs/*.md and sim/scenario/README.md (when it exists) must
point to an existing file or directory, and a #fragment into a markdown file must name one of
its headings, slugged as GitHub does (lower case; every character that is not a letter, a
digit, a mark, '_', '-' or a space removed; spaces to '-'; a repeated heading gets -1, -2, ...)
or an <a name|id="..."> anchor. Links with a scheme (https:, mailto:, ...) are not checked;
code blocks and code spans are skipped. Each bad link is reported as FILE:LINE: link: reason.

Usage: tests/docs/check_links.py [--root DIR] [FILE.md ...]
  --root DIR   the source tree (default: two levels above this script)
  FILE.md ...  check these files instead of the default set (paths relative to DIR or absolute)
Exit status: 0 all links good, 1 a bad link, 2 bad usage. Python 3 standard library only.
"""
import argparse
import glob
import os
import re
import sys
import unicodedata
import urllib.parse

SCHEME = re.compile(r"^[A-Za-z][A-Za-z0-9+.-]*:")
FENCE = re.compile(r"^ {0,3}(`{3,}|~{3,})")
ATX = re.compile(r"^ {0,3}(#{1,6})(?:[ \t]+(.*?))?[ \t]*$")
REFDEF = re.compile(r"^ {0,3}\[([^\]]+)\]:[ \t]*(<[^>]*>|\S+)")
HTML_ANCHOR = re.compile(r"<a\s+[^>]*?(?:name|id)\s*=\s*[\"']([^\"']+)[\"']", re.I)


def default_files(root):
    files = [os.path.join(root, "README.md")]
    files += sorted(glob.glob(os.path.join(root, "docs", "*.md")))
    scenario_readme = os.path.join(root, "sim", "scenario", "README.md")
    if os.path.exists(scenario_readme):
        files.append(scenario_readme)
    return [f for f in files if os.path.exists(f)]


def blank_code_spans(line):
    """The line with every code span replaced by spaces (columns kept)."""
    out = []
    i = 0
    n = len(line)
    while i < n:
        if line[i] == "`":
            j = i
            while j < n and line[j] == "`":
                j += 1
            run = line[i:j]
            end = line.find(run, j)
            # A closing run must be exactly as long (not part of a longer run).
            while end != -1 and end + len(run) < n and line[end + len(run)] == "`":
                end = line.find(run, end + len(run) + 1)
            if end == -1:
                out.append(run)
                i = j
            else:
                out.append(" " * (end + len(run) - i))
                i = end + len(run)
        else:
            out.append(line[i])
            i += 1
    return "".join(out)


def prose_lines(text, blank_code=True):
    """(line number, text) of the lines outside fenced code blocks, code spans blanked
    (kept with blank_code=False: a heading's slug is made from its code spans' text too)."""
    fence = None
    for number, line in enumerate(text.split("\n"), start=1):
        m = FENCE.match(line)
        if fence is None:
            if m:
                fence = m.group(1)
                continue
            yield number, blank_code_spans(line) if blank_code else line
        elif m and m.group(1)[0] == fence[0] and len(m.group(1)) >= len(fence) \
                and line.strip() == m.group(1):
            fence = None


def heading_text(raw):
    """What GitHub renders of a heading's inline markdown, as plain text."""
    s = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", raw)   # links and images: their text
    s = re.sub(r"!?\[([^\]]*)\]\[[^\]]*\]", r"\1", s)    # reference links
    s = re.sub(r"<[^>]+>", "", s)                         # inline HTML
    s = s.replace("`", "").replace("*", "")
    s = re.sub(r"\\(.)", r"\1", s)                        # backslash escapes
    return s.strip()


def github_slug(text):
    out = []
    for ch in text.lower():
        if ch in "-_ ":
            out.append(ch)
        elif unicodedata.category(ch)[0] in "LNM":
            out.append(ch)
    return "".join(out).replace(" ", "-")


def anchors_of(path, cache):
    if path in cache:
        return cache[path]
    with open(path, encoding="utf-8") as f:
        text = f.read()
    anchors = set()
    seen = {}
    prev = ""
    for _, line in prose_lines(text, blank_code=False):
        title = None
        m = ATX.match(line)
        if m:
            title = re.sub(r"[ \t]+#+[ \t]*$", "", m.group(2) or "")
            if re.fullmatch(r"#+", title or ""):
                title = ""
        elif re.fullmatch(r" {0,3}(=+|-+)[ \t]*", line) and prev.strip() \
                and not prev.lstrip().startswith(("|", "-", "*", "+", ">")) \
                and not ATX.match(prev):
            title = prev.strip()
        if title is not None:
            slug = github_slug(heading_text(title))
            if slug in seen:
                seen[slug] += 1
                slug = "%s-%d" % (slug, seen[slug])
            else:
                seen[slug] = 0
            anchors.add(slug)
        for a in HTML_ANCHOR.findall(line):
            anchors.add(a)
        prev = line
    cache[path] = anchors
    return anchors


def inline_links(line):
    """(column, destination) of every inline link or image [text](destination "title")."""
    i = 0
    while True:
        k = line.find("](", i)
        if k == -1:
            return
        if k > 0 and line[k - 1] == "\\":
            i = k + 2
            continue
        j = k + 2
        while j < len(line) and line[j] in " \t":
            j += 1
        if j < len(line) and line[j] == "<":
            end = line.find(">", j)
            if end == -1:
                i = k + 2
                continue
            dest = line[j + 1:end]
            i = end + 1
        else:
            depth = 0
            start = j
            while j < len(line):
                c = line[j]
                if c == "\\":
                    j += 2
                    continue
                if c == "(":
                    depth += 1
                elif c == ")":
                    if depth == 0:
                        break
                    depth -= 1
                elif c in " \t" and depth == 0:
                    break
                j += 1
            dest = line[start:j]
            i = j
        yield k + 2, dest


def check_link(source, number, dest, root, cache):
    """The reason the link is bad, or None."""
    if not dest or SCHEME.match(dest) or dest.startswith("//"):
        return None
    path_part, _, fragment = dest.partition("#")
    path_part = urllib.parse.unquote(path_part)
    if path_part.startswith("/"):
        target = os.path.join(root, path_part.lstrip("/"))
    elif path_part:
        target = os.path.join(os.path.dirname(source), path_part)
    else:
        target = source
    target = os.path.normpath(target)
    if not os.path.exists(target):
        return "no such file: %s" % os.path.relpath(target, root)
    if fragment and target.endswith(".md") and os.path.isfile(target):
        anchor = urllib.parse.unquote(fragment)
        if anchor not in anchors_of(target, cache):
            return "no heading #%s in %s" % (anchor, os.path.relpath(target, root))
    return None


def check_file(path, root, cache):
    with open(path, encoding="utf-8") as f:
        text = f.read()
    problems = []
    count = 0
    for number, line in prose_lines(text):
        dests = [d for _, d in inline_links(line)]
        m = REFDEF.match(line)
        if m:
            dests.append(m.group(2).strip("<>"))
        for dest in dests:
            if dest and not SCHEME.match(dest) and not dest.startswith("//"):
                count += 1
            reason = check_link(path, number, dest, root, cache)
            if reason:
                problems.append("%s:%d: %s: %s" % (os.path.relpath(path, root), number, dest,
                                                   reason))
    return count, problems


def main(argv):
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--root", default=os.path.normpath(os.path.join(here, "..", "..")))
    parser.add_argument("files", nargs="*")
    args = parser.parse_args(argv)
    root = os.path.abspath(args.root)
    if args.files:
        files = [f if os.path.isabs(f) else os.path.join(root, f) for f in args.files]
        missing = [f for f in files if not os.path.isfile(f)]
        if missing:
            print("check_links: no such file: %s" % ", ".join(missing), file=sys.stderr)
            return 2
    else:
        files = default_files(root)
        if not files:
            print("check_links: no markdown files under %s" % root, file=sys.stderr)
            return 2
    cache = {}
    total = 0
    problems = []
    for f in files:
        count, bad = check_file(os.path.abspath(f), root, cache)
        total += count
        problems += bad
    for p in problems:
        print(p)
    if problems:
        print("check_links: %d bad link(s) of %d relative links in %d files"
              % (len(problems), total, len(files)))
        return 1
    print("check_links: %d relative links in %d files, all resolve" % (total, len(files)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
