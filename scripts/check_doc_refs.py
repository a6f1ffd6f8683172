#!/usr/bin/env python3
"""The repository explains itself: every reference in a comment or a document points into it.

Usage: check_doc_refs.py [ROOT]        check the tree at ROOT (default: this script's repo)
       check_doc_refs.py --self-test   check that the checker fails on mutated copies

Checked (exit 1 and one line per offence, file:line: what):
- Source files (C++, CMake, Python, shell, TOML under the module folders and scripts/) and the
  Markdown documents cite no outside note: no design-note section ("DESIGN §n", "DESIGN.md"),
  no design tag ("[D1]"), nothing under ../shared, no issue number ("issue 8"), and source
  files no commit hash (history belongs in git).
- Every `docs/NAME.md`, `docs/NAME.md#anchor` or `README.md#anchor` named in a source file, and
  every relative Markdown link [text](path#anchor) in a document, names a file that exists and
  a heading anchor that file has (GitHub's rule: the heading text in lower case, punctuation
  other than '-' and '_' dropped, each space a '-', a repeated heading numbered -1, -2, ...).
- docs/model.md's section "Old references and their anchors" may name the old tags: it is
  the map from them to the anchors (commit messages still cite them).
"""

import os
import re
import shutil
import sys
import tempfile

SOURCE_DIRS = ["ice", "ship", "coupling", "src", "tests", "bench", "fuzz", "scripts", "assets",
               "cmake"]
SOURCE_SUFFIXES = (".cpp", ".hpp", ".h", ".py", ".sh", ".cmake", ".toml", "CMakeLists.txt")
SKIP_DIRS = {"build", ".git", "wip", "__pycache__"}
THIS = os.path.basename(__file__)
MAP_SECTION = "Old references and their anchors"  # in docs/model.md: allowed to name old tags

# Outside references, in comments and documents alike. The words are split so that this file
# does not flag itself.
OUTSIDE = [
    (re.compile(r"\b" + "DES" + r"IGN(\.md)?\b"), "cites the outside design note"),
    (re.compile(r"\[D[0-9]+\]"), "cites a design tag [Dn]"),
    (re.compile(r"(\.\./|/work/)" + "sha" + r"red\b|\b" + "sha" + r"red/[A-Za-z]"),
     "points into ../shared"),
    (re.compile(r"\bSTY" + r"LE(\.md| [0-9])"), "cites the outside style note"),
    (re.compile(r"\b[Ii]ssues? #?[0-9]+\b|(?<![\w&])#[0-9]{1,4}\b(?! *[-+*/=<>])"),
     "cites an issue number"),
]
# A commit hash: 7 to 40 lower-case hex digits with at least one letter and one digit, not a
# 0x literal, not part of a longer word.
HASH = re.compile(r"(?<![\w.])(?!0x)(?=[0-9a-f]*[a-f])(?=[0-9a-f]*[0-9])[0-9a-f]{7,40}(?!\w)")
# docs/… or README.md references inside source files.
DOC_REF = re.compile(r"\b((?:docs/[\w./-]*?|README)\.md)(#[\w-]+)?")
# Markdown links [text](target) with a relative target, and bare `docs/x.md#y` in code spans.
MD_LINK = re.compile(r"\]\(([^)\s]+)\)")


def github_anchor(text):
    """The anchor GitHub gives a heading's text."""
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)  # a link shows its text
    text = text.replace("`", "").strip().lower()
    text = "".join(ch for ch in text if ch.isalnum() or ch in " -_")
    return text.replace(" ", "-")


def anchors_of(path, cache={}):
    """The set of heading anchors of a Markdown file (headings in code fences do not count)."""
    if path in cache:
        return cache[path]
    seen = {}
    result = set()
    fence = False
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.lstrip().startswith("```"):
                fence = not fence
                continue
            m = None if fence else re.match(r"#{1,6}\s+(.*?)\s*#*\s*$", line)
            if m:
                a = github_anchor(m.group(1))
                n = seen.get(a, 0)
                seen[a] = n + 1
                result.add(a if n == 0 else f"{a}-{n}")
    cache[path] = result
    return result


def check_target(root, base_dir, target, where, errors):
    """A relative path (to base_dir) with an optional #anchor: the file exists, the anchor too."""
    path, _, anchor = target.partition("#")
    full = os.path.normpath(os.path.join(base_dir, path)) if path else where[0]
    if not full.startswith(root):
        return  # outside the repository (e.g. a link to the GitHub site): not checked
    if not os.path.exists(full):
        errors.append(f"{rel(root, where[0])}:{where[1]}: {target}: no such file")
        return
    if anchor and full.endswith(".md") and anchor not in anchors_of(full):
        errors.append(f"{rel(root, where[0])}:{where[1]}: {target}: no heading #{anchor}")


def rel(root, path):
    return os.path.relpath(path, root)


def walk(root, top):
    for d, dirs, files in os.walk(os.path.join(root, top)):
        dirs[:] = sorted(x for x in dirs if x not in SKIP_DIRS and not x.startswith("build"))
        for name in sorted(files):
            yield os.path.join(d, name)


def source_files(root):
    top_cmake = os.path.join(root, "CMakeLists.txt")
    if os.path.exists(top_cmake):
        yield top_cmake
    for top in SOURCE_DIRS:
        for path in walk(root, top):
            if path.endswith(SOURCE_SUFFIXES) and os.path.basename(path) != THIS:
                yield path


def markdown_files(root):
    yield os.path.join(root, "README.md")
    for top in ["docs"] + SOURCE_DIRS:
        for path in walk(root, top):
            if path.endswith(".md"):
                yield path


def check_sources(root, errors):
    for path in source_files(root):
        with open(path, encoding="utf-8", errors="replace") as f:
            for no, line in enumerate(f, 1):
                for pattern, what in OUTSIDE:
                    m = pattern.search(line)
                    if m:
                        errors.append(f"{rel(root, path)}:{no}: {what}: {m.group(0)!r}")
                m = HASH.search(line)
                if m:
                    errors.append(f"{rel(root, path)}:{no}: cites a commit hash: {m.group(0)!r}")
                for m in DOC_REF.finditer(line):
                    check_target(root, root, m.group(1) + (m.group(2) or ""), (path, no), errors)


def check_markdown(root, errors):
    for path in markdown_files(root):
        if not os.path.exists(path):
            continue
        in_map = False
        fence = False
        with open(path, encoding="utf-8") as f:
            for no, line in enumerate(f, 1):
                if line.lstrip().startswith("```"):
                    fence = not fence
                heading = re.match(r"#{1,6}\s+(.*?)\s*$", line) if not fence else None
                if heading:
                    in_map = heading.group(1) == MAP_SECTION
                if not in_map:
                    for pattern, what in OUTSIDE:
                        m = pattern.search(line)
                        if m:
                            errors.append(f"{rel(root, path)}:{no}: {what}: {m.group(0)!r}")
                for m in MD_LINK.finditer(line):
                    target = m.group(1).strip("<>")
                    if re.match(r"[a-z]+:", target):
                        continue  # http:, https:, mailto:
                    check_target(root, os.path.dirname(path), target, (path, no), errors)
                for m in re.finditer(r"`((?:docs/[\w./-]*?|README)\.md#[\w-]+)`", line):
                    check_target(root, root, m.group(1), (path, no), errors)


def check(root):
    root = os.path.abspath(root)
    errors = []
    check_sources(root, errors)
    check_markdown(root, errors)
    return errors


def self_test(root):
    """Each mutation of a copy of the tree must be caught; the unmutated copy must pass."""
    mutations = [
        ("ice/self_test_a.hpp", "// The bond law (DES" "IGN §2).\n"),
        ("ice/self_test_b.hpp", "// Damping from restitution [D" "1].\n"),
        ("ice/self_test_c.hpp", "// See ../sha" "red/notes.md.\n"),
        ("ice/self_test_d.hpp", "// Added for iss" "ue 12.\n"),
        ("ice/self_test_e.hpp", "// Taken back in ce789ce.\n"),
        ("ice/self_test_f.hpp", "// docs/model.md#no-such-section-anywhere\n"),
        ("ice/self_test_g.hpp", "// docs/no-such-file.md\n"),
        ("docs/self_test_h.md", "# T\n\nSee [the model](model.md#no-such-section-anywhere).\n"),
        ("docs/self_test_i.md", "# T\n\nAs DES" "IGN §5 says.\n"),
    ]
    with tempfile.TemporaryDirectory() as tmp:
        copy = os.path.join(tmp, "repo")
        ignore = shutil.ignore_patterns("build*", ".git", "wip", "__pycache__")
        shutil.copytree(root, copy, ignore=ignore)
        base = check(copy)
        if base:
            print("self-test: the unmutated copy fails:\n" + "\n".join(base))
            return 1
        failed = 0
        for name, text in mutations:
            path = os.path.join(copy, name)
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
            errors = check(copy)
            os.remove(path)
            caught = [e for e in errors if e.startswith(name + ":")]
            print(f"self-test: {name}: {'caught: ' + caught[0] if caught else 'NOT CAUGHT'}")
            failed += not caught
        if failed:
            print(f"self-test: {failed} mutation(s) not caught")
            return 1
    print(f"self-test: all {len(mutations)} mutations caught")
    return 0


def main(argv):
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    if len(argv) > 1 and argv[1] == "--self-test":
        return self_test(argv[2] if len(argv) > 2 else here)
    root = argv[1] if len(argv) > 1 else here
    errors = check(root)
    for e in errors:
        print(e)
    ok = "check_doc_refs: every reference resolves"
    print(f"check_doc_refs: {len(errors)} offence(s)" if errors else ok)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
