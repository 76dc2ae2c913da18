#!/usr/bin/env python3
"""Checks the links of the user documentation (README.md and docs/**/*.md).

Every relative link and image must resolve to a file inside the repository,
and a link with a #fragment must name a heading of the file it points to
(GitHub's heading anchors). No document may send a reader outside the
repository (e.g. to ../shared, the team's own materials). Web links
(http:, https:, mailto:) are not fetched.

    check_links.py ROOT        check ROOT/README.md and ROOT/docs/**/*.md
    check_links.py --selftest  check that the checker finds each kind of
                               broken link (and passes a good set)

Exit status 0: every link resolves; 1: a broken link (each is listed as
file:line: target: reason); 2: bad usage.
"""

import os
import re
import sys
import tempfile

FENCE = re.compile(r"^\s*(```|~~~)")
INLINE_CODE = re.compile(r"`+[^`]*`+")
# [text](target) and ![alt](target); target without spaces, optional "title".
INLINE_LINK = re.compile(r"!?\[(?:[^\]\[]|\[[^\]]*\])*\]\(\s*<?([^)\s>]*)>?(?:\s+\"[^\"]*\")?\s*\)")
REFERENCE_DEF = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s+.*)?$")
HTML_LINK = re.compile(r"<(?:a|img)\s[^>]*?(?:href|src)\s*=\s*\"([^\"]*)\"", re.IGNORECASE)
HEADING = re.compile(r"^\s{0,3}(#{1,6})\s+(.*?)\s*#*\s*$")
EXTERNAL = re.compile(r"^[a-zA-Z][a-zA-Z0-9+.-]*:")


def documents(root):
    """README.md and every Markdown file under docs/, sorted."""
    found = []
    readme = os.path.join(root, "README.md")
    if os.path.isfile(readme):
        found.append(readme)
    for folder, _, files in os.walk(os.path.join(root, "docs")):
        found.extend(os.path.join(folder, f) for f in files if f.endswith(".md"))
    return sorted(found)


def prose_lines(path):
    """(line number, text) of the lines outside fenced code, inline code removed."""
    with open(path, encoding="utf-8") as handle:
        lines = handle.read().split("\n")
    in_fence = False
    for number, line in enumerate(lines, start=1):
        if FENCE.match(line):
            in_fence = not in_fence
            continue
        if not in_fence:
            yield number, INLINE_CODE.sub("", line)


def slug(heading):
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to -."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # keep link text only
    text = re.sub(r"<[^>]+>", "", text).strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path, cache):
    """Every heading anchor of a Markdown file, with GitHub's -1, -2 for repeats."""
    if path not in cache:
        seen = {}
        result = set()
        with open(path, encoding="utf-8") as handle:
            lines = handle.read().split("\n")
        in_fence = False
        for line in lines:
            if FENCE.match(line):
                in_fence = not in_fence
                continue
            match = HEADING.match(line) if not in_fence else None
            if match:
                base = slug(match.group(2))
                count = seen.get(base, 0)
                seen[base] = count + 1
                result.add(base if count == 0 else "%s-%d" % (base, count))
        cache[path] = result
    return cache[path]


def targets(line):
    for pattern in (INLINE_LINK, HTML_LINK, REFERENCE_DEF):
        for match in pattern.finditer(line):
            yield match.group(1)


def check_target(root, document, target, cache):
    """The reason `target` (a link in `document`) is broken, or None."""
    if EXTERNAL.match(target):
        return None
    if not target:
        return "empty link"
    path_part, _, fragment = target.partition("#")
    if path_part:
        resolved = os.path.realpath(os.path.join(os.path.dirname(document), path_part))
        inside = os.path.realpath(root)
        if os.path.commonpath([resolved, inside]) != inside:
            return "points outside the repository"
        if not os.path.exists(resolved):
            return "no such file"
    else:
        resolved = document
    if fragment:
        if not resolved.endswith(".md") or not os.path.isfile(resolved):
            return "an anchor into a file that is not Markdown"
        if fragment not in anchors(resolved, cache):
            return "no heading with anchor #" + fragment
    return None


def broken_links(root):
    """(file, line, target, reason) of every broken link under `root`."""
    problems = []
    cache = {}
    docs = documents(root)
    if not docs:
        problems.append((root, 0, "", "no README.md and no docs/*.md found"))
    for document in docs:
        for number, line in prose_lines(document):
            if "../shared" in line:
                problems.append((document, number, "../shared", "team materials, not product"))
            for target in targets(line):
                reason = check_target(root, document, target, cache)
                if reason:
                    problems.append((document, number, target, reason))
    return problems


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as handle:
        handle.write(text)


def selftest():
    """The checker passes a good tree and finds each kind of broken link."""
    good_readme = ("# Tool\n\nSee [studies](docs/studies.md#the-study-file), "
                   "![shot](docs/shot.png), [here](#tool) and [web](https://example.org).\n"
                   "```\n[not a link](missing.md)\n```\n`[code](missing.md)`\n")
    good_doc = ("# Studies\n\n## The study file\n\n## Keys: `a.b` (mm)\n\n"
                "Back to the [README](../README.md#tool), [keys](#keys-ab-mm).\n")
    broken = {
        "missing file": "[x](docs/nothing.md)",
        "missing image": "![x](docs/nothing.png)",
        "missing anchor": "[x](docs/studies.md#no-such-heading)",
        "missing local anchor": "[x](#nowhere)",
        "outside the repository": "[x](../outside.md)",
        "shared materials": "see ../shared/notes.md",
        "html image": '<img src="docs/nothing.png">',
        "reference definition": "[x]: docs/nothing.md",
    }
    failures = []
    with tempfile.TemporaryDirectory() as scratch:
        root = os.path.join(scratch, "repo")
        write(os.path.join(root, "README.md"), good_readme)
        write(os.path.join(root, "docs", "studies.md"), good_doc)
        write(os.path.join(root, "docs", "shot.png"), "png")
        write(os.path.join(scratch, "outside.md"), "# Outside\n")
        problems = broken_links(root)
        if problems:
            failures.append("good tree reported broken: %s" % problems)
        for name, line in broken.items():
            write(os.path.join(root, "README.md"), good_readme + line + "\n")
            if not broken_links(root):
                failures.append("not detected: " + name)
    for failure in failures:
        print("selftest: " + failure)
    print("selftest: %s" % ("FAILED" if failures else "ok, %d broken kinds detected" % len(broken)))
    return 1 if failures else 0


def main(argv):
    if argv[1:] == ["--selftest"]:
        return selftest()
    if len(argv) != 2 or not os.path.isdir(argv[1]):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    root = argv[1]
    problems = broken_links(root)
    for document, number, target, reason in problems:
        print("%s:%d: %s: %s" % (os.path.relpath(document, root), number, target, reason))
    count = sum(1 for _ in documents(root))
    print("%d documents, %s" % (count, "%d broken links" % len(problems) if problems else "every link resolves"))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
