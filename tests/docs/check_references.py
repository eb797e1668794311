#!/usr/bin/env python3
"""Every reference in a comment resolves to something in the repository.

Scans the comments of core/, port_*/, harness/, bench/ and tests/ (C++ `//` and `/* */`, `#` in
CMake, Python, shell and YAML files) and the Markdown files there and in docs/, and fails, naming
file:line, when
  - a comment names `DESIGN.md` (the design lives in docs/design.md; DESIGN.md is not in a clone),
  - `docs/<file>.md "<section>"` names a file that does not exist or a heading that is not in it,
  - "erratum N" has no anchor `<a id="erratum-N">` in docs/design.md,
  - a file name `*.hpp`, `*.cpp`, `*.md` names no file of the repository.
A file name resolves relative to the repository root, to the referring file's folder or to
core/ (include paths such as dodge/plan/cc_mpc.hpp); a bare name (`kalman.hpp`) or a path tail
(`plan/cc_mpc.hpp`) resolves when exactly that name or tail is in the tree.

Usage: check_references.py <source dir> [files...]   (files: check only these, for the test of
the checker itself; by default the whole tree).
"""
import os
import re
import sys

SCANNED_DIRS = ("core", "port_host", "port_jetson", "harness", "bench", "tests", "docs")
NOT_SCANNED = ("tests/golden/data/", "tests/qp/data/")  # recorded data, not comments
CPP_EXT = (".hpp", ".cpp", ".h", ".cc", ".inc")
HASH_EXT = (".py", ".sh", ".cmake", ".yaml", ".yml", ".txt")

DESIGN_SECTION_RE = re.compile(r'(docs/[A-Za-z0-9_./-]+\.md)\s+"([^"]+)"')
DESIGN_MD_RE = re.compile(r'(?<![A-Za-z0-9_/.-])DESIGN\.md')
ERRATUM_RE = re.compile(r'\berrat(?:um|a)\s+(\d+(?:\s*(?:[-–,]|and)\s*\d+)*)', re.IGNORECASE)
FILE_RE = re.compile(r'(?<![A-Za-z0-9_./-])((?:\.\./)*[A-Za-z0-9_][A-Za-z0-9_./{},-]*\.(?:hpp|cpp|md))(?![A-Za-z0-9_])')
HEADING_RE = re.compile(r'^\s{0,3}#{1,6}\s+(.*?)\s*#*\s*$')
ANCHOR_RE = re.compile(r'<a\s+id="([^"]+)"')


def repo_files(root):
    out = []
    for dirpath, dirnames, filenames in os.walk(root):
        rel_dir = os.path.relpath(dirpath, root)
        rel_dir = "" if rel_dir == "." else rel_dir
        dirnames[:] = [d for d in dirnames
                       if not (d.startswith(".") or (not rel_dir and d.startswith("build")))]
        for f in filenames:
            out.append(os.path.join(rel_dir, f) if rel_dir else f)
    return out


def comment_lines(path, text):
    """(line number, comment text) of every comment line of a source file; every line of a .md."""
    lines = text.split("\n")
    if path.endswith(".md"):
        for i, line in enumerate(lines, 1):
            yield i, line
        return
    if path.endswith(CPP_EXT):
        in_block = False
        for i, line in enumerate(lines, 1):
            comment = ""
            rest = line
            while rest:
                if in_block:
                    end = rest.find("*/")
                    if end < 0:
                        comment += rest
                        rest = ""
                    else:
                        comment += rest[:end]
                        rest = rest[end + 2:]
                        in_block = False
                    continue
                # Skip string literals so that "//" inside them is not a comment.
                m = re.search(r'//|/\*|"', rest)
                if not m:
                    break
                if m.group(0) == "//":
                    comment += rest[m.end():]
                    break
                if m.group(0) == "/*":
                    in_block = True
                    rest = rest[m.end():]
                    continue
                close = re.search(r'(?<!\\)"', rest[m.end():])
                rest = rest[m.end() + close.end():] if close else ""
            if comment:
                yield i, comment
        return
    if path.endswith(HASH_EXT) or os.path.basename(path) in ("CMakeLists.txt",):
        for i, line in enumerate(lines, 1):
            pos = line.find("#")
            if pos >= 0:
                yield i, line[pos + 1:]


def expand_numbers(spec):
    numbers = []
    for part in re.split(r'\s*(?:,|and)\s*', spec):
        bounds = re.split(r'\s*[-–]\s*', part.strip())
        if len(bounds) == 2 and bounds[0].isdigit() and bounds[1].isdigit():
            numbers.extend(range(int(bounds[0]), int(bounds[1]) + 1))
        elif bounds[0].isdigit():
            numbers.append(int(bounds[0]))
    return numbers


def headings_of(path):
    headings, anchors = set(), set()
    try:
        with open(path, encoding="utf-8") as f:
            for line in f:
                m = HEADING_RE.match(line)
                if m:
                    headings.add(m.group(1).strip().lower())
                anchors.update(ANCHOR_RE.findall(line))
    except OSError:
        pass
    return headings, anchors


def main(argv):
    root = os.path.abspath(argv[1])
    files = repo_files(root)
    file_set = set(files)
    basenames = {}
    for f in files:
        basenames.setdefault(os.path.basename(f), []).append(f)
    design_path = os.path.join(root, "docs", "design.md")
    _, design_anchors = headings_of(design_path)
    heading_cache = {}

    def resolves(ref, referrer):
        ref = re.sub(r"/\.(?:hpp|cpp)$", "", ref.rstrip(".,"))  # name.hpp/.cpp
        if "{" in ref:  # brace lists such as static_constraint.{hpp,cpp}
            return True
        candidates = [ref, os.path.normpath(os.path.join(os.path.dirname(referrer), ref)),
                      os.path.join("core", ref)]
        if any(c in file_set for c in candidates):
            return True
        if "/" not in ref:
            return ref in basenames
        tail = "/" + ref.lstrip("./")
        return any(f.endswith(tail) for f in files)

    if len(argv) > 2:
        to_scan = [os.path.relpath(os.path.abspath(p), root) for p in argv[2:]]
    else:
        to_scan = [f for f in files if f.split("/")[0] in SCANNED_DIRS
                   and not f.startswith(NOT_SCANNED)
                   and (f.endswith(CPP_EXT + HASH_EXT + (".md",)) or f.endswith("CMakeLists.txt"))]

    failures = []
    for rel in sorted(to_scan):
        if rel == "tests/docs/check_references.py":
            continue  # its own docstring names the patterns it looks for
        try:
            with open(os.path.join(root, rel), encoding="utf-8") as f:
                text = f.read()
        except (OSError, UnicodeDecodeError):
            continue
        for line_no, comment in comment_lines(rel, text):
            where = f"{rel}:{line_no}"
            for m in DESIGN_MD_RE.finditer(comment):
                failures.append(f"{where}: names DESIGN.md, which is not in the repository "
                                f"(point to docs/design.md \"<section>\")")
            if re.search(r'docs/[A-Za-z0-9_./-]+\.md\s+"[^"]*$', comment):
                failures.append(f"{where}: a docs/<file>.md \"<section>\" reference split across "
                                f"lines (keep it on one line so it can be checked)")
            for m in DESIGN_SECTION_RE.finditer(comment):
                doc, section = m.group(1), m.group(2)
                doc_path = os.path.join(root, doc)
                if not os.path.isfile(doc_path):
                    failures.append(f"{where}: {doc} does not exist")
                    continue
                if doc not in heading_cache:
                    heading_cache[doc] = headings_of(doc_path)[0]
                if section.strip().lower() not in heading_cache[doc]:
                    failures.append(f"{where}: {doc} has no heading \"{section}\"")
            for m in ERRATUM_RE.finditer(comment):
                for n in expand_numbers(m.group(1)):
                    if f"erratum-{n}" not in design_anchors:
                        failures.append(f"{where}: erratum {n} has no anchor "
                                        f"<a id=\"erratum-{n}\"> in docs/design.md")
            for m in FILE_RE.finditer(comment):
                ref = m.group(1)
                if ref.endswith("DESIGN.md"):
                    continue  # reported above
                if not resolves(ref, rel):
                    failures.append(f"{where}: {ref} names no file of the repository")

    for f in failures:
        print(f)
    print(f"check_references: {len(to_scan)} files, {len(failures)} unresolved references")
    return 1 if failures else 0


if __name__ == "__main__":
    if len(sys.argv) < 2:
        print(__doc__)
        sys.exit(2)
    sys.exit(main(sys.argv))
