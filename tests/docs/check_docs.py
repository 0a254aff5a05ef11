#!/usr/bin/env python3
"""Checks that the documentation matches the tree and the executable.

    tests/docs/check_docs.py SOURCE_DIR ROCKFILL [--dem-only]

SOURCE_DIR is the repository's root, ROCKFILL the built executable;
--dem-only: ROCKFILL was built with -DROCKFILL_WITH_COUPLING=OFF, so the
guide may document scene types (the coupled one) that it does not know.
Checks:

  readme-length  README.md has at most 300 lines;
  layout         the table under '## Layout' in README.md (the names in
                 backquotes in its first column) names every code folder
                 (every folder directly holding a .h or .cc file under dem/,
                 fem/, coupling/ and cases/), and every path it names exists
                 (a name with '*' must match a file); a folder under those
                 roots that holds no code itself but has code folders below
                 it (dem/, cases/scenes/ if it had no code) is too coarse;
  parameters     docs/user-guide.md has a heading '### Scene type `TYPE`' for
                 every scene type the executable knows (the allowed values of
                 scene/type in 'rockfill print-parameters'), and under it a
                 table row naming each parameter of that type as `sub/name`,
                 as 'rockfill print-parameters --set scene/type=TYPE' prints
                 them; a heading of an unknown type, or a row of a parameter
                 the type does not have, fails too;
  references     no file of the repository refers to the team's shared
                 folder beside the repository (a path of the parent folder:
                 ".." + "/shared/"), which a user of the repository does
                 not have.

Each failure names what is missing; the exit status is 1 if any check fails.
"""

import fnmatch
import os
import re
import subprocess
import sys

CODE_ROOTS = ("dem", "fem", "coupling", "cases")
MAX_README_LINES = 300
SHARED = ".." + "/shared/"  # written in two parts, so that this file passes


def tracked_files(root):
    """The repository's files (git ls-files; else a walk without builds)."""
    try:
        out = subprocess.run(["git", "-C", root, "ls-files"], check=True,
                             capture_output=True, text=True).stdout
        files = [f for f in out.splitlines() if f]
        if files:
            return [f for f in files if os.path.exists(os.path.join(root, f))]
    except (OSError, subprocess.CalledProcessError):
        pass
    files = []
    for d, subdirs, names in os.walk(root):
        rel = os.path.relpath(d, root)
        subdirs[:] = [s for s in subdirs
                      if not s.startswith(".") and not s.startswith("build")
                      and not (rel == "." and s == "results")]
        files += [os.path.normpath(os.path.join(rel, n)) for n in names]
    return files


def code_folders(files):
    return {os.path.dirname(f) for f in files
            if f.endswith((".h", ".cc")) and f.split("/")[0] in CODE_ROOTS
            and os.path.dirname(f)}


def section(text, heading_re):
    """The text from a heading matching heading_re to the next heading of the
    same or a higher level."""
    m = re.search(heading_re, text, re.M)
    if not m:
        return None
    level = len(m.group(0)) - len(m.group(0).lstrip("#"))
    rest = text[m.end():]
    n = re.search(r"^#{1,%d} " % level, rest, re.M)
    return rest[:n.start()] if n else rest


def check_readme_length(root, fail):
    with open(os.path.join(root, "README.md"), encoding="utf-8") as f:
        n = len(f.read().splitlines())
    if n > MAX_README_LINES:
        fail("readme-length", f"README.md has {n} lines, more than "
             f"{MAX_README_LINES}: move details to docs/")


def check_layout(root, files, fail):
    with open(os.path.join(root, "README.md"), encoding="utf-8") as f:
        text = f.read()
    sec = section(text, r"^## Layout\s*$")
    if sec is None:
        fail("layout", "README.md has no '## Layout' section")
        return
    named = []
    for line in sec.splitlines():
        if line.startswith("|") and not re.match(r"^\|\s*-", line):
            first = line.strip().strip("|").split("|")[0]
            named += re.findall(r"`([^`]+)`", first)
    named = [n.rstrip("/") for n in named]
    if not named:
        fail("layout", "the '## Layout' table of README.md names no folder "
             "(first column, in backquotes)")
        return
    dirs = {os.path.dirname(f) for f in files}
    for d in list(dirs):
        while d:
            d = os.path.dirname(d)
            dirs.add(d)
    code = code_folders(files)
    for n in named:
        if "*" in n:
            if not any(fnmatch.fnmatch(f, n) for f in files):
                fail("layout", f"README.md's layout table names '{n}', which "
                     "matches no file of the repository")
        elif n not in dirs and n not in files:
            fail("layout", f"README.md's layout table names '{n}', which is "
                 "not a folder or file of the repository")
        elif n in dirs and n not in code and n.split("/")[0] in CODE_ROOTS \
                and any(c.startswith(n + "/") for c in code):
            fail("layout", f"README.md's layout table names '{n}', which holds "
                 "no code itself: name its code folders instead")
    for c in sorted(code - set(named)):
        fail("layout", f"code folder '{c}' is missing from the layout table "
             "of README.md")


def print_parameters(rockfill, scene_type):
    out = subprocess.run([rockfill, "print-parameters", "--set",
                          f"scene/type={scene_type}"],
                         check=True, capture_output=True, text=True).stdout
    return out


def parameter_paths(printed):
    """Every parameter path (sub/sub/name) of a print-parameters output."""
    stack, paths = [], []
    for line in printed.splitlines():
        s = line.strip()
        if not s or s.startswith("#"):
            continue
        m = re.match(r"subsection\s+(.*\S)\s*$", s)
        if m:
            stack.append(m.group(1))
            continue
        if s == "end":
            stack.pop()
            continue
        m = re.match(r"set\s+(.*?)\s*=", s)
        if m:
            paths.append("/".join(stack + [m.group(1)]))
    return paths


def scene_types(rockfill):
    """The scene types of this executable: the allowed values of scene/type."""
    printed = print_parameters(rockfill, "box")
    m = re.search(r"\[Selection\s+([^\]]*)\]\s*\n\s*set type\s*=", printed)
    if not m:
        raise RuntimeError("print-parameters shows no selection for scene/type")
    return [t.strip() for t in m.group(1).split("|") if t.strip()]


def check_parameters(root, rockfill, dem_only, fail):
    with open(os.path.join(root, "docs", "user-guide.md"), encoding="utf-8") as f:
        guide = f.read()
    try:
        types = scene_types(rockfill)
    except (OSError, subprocess.CalledProcessError, RuntimeError) as e:
        fail("parameters", f"cannot list the scene types with {rockfill}: {e}")
        return
    documented = re.findall(r"^### Scene type `([^`]+)`\s*$", guide, re.M)
    for t in documented:
        if t not in types and not dem_only:
            fail("parameters", f"docs/user-guide.md documents scene type '{t}', "
                 f"which {os.path.basename(rockfill)} does not know "
                 f"(its types: {', '.join(types)})")
    for t in types:
        sec = section(guide, r"^### Scene type `" + re.escape(t) + r"`\s*$")
        if sec is None:
            fail("parameters", f"docs/user-guide.md has no heading "
                 f"'### Scene type `{t}`'")
            continue
        rows = set(re.findall(r"^\|\s*`([^`]+)`\s*\|", sec, re.M))
        paths = parameter_paths(print_parameters(rockfill, t))
        for p in paths:
            if p not in rows:
                fail("parameters", f"docs/user-guide.md, scene type '{t}': "
                     f"parameter `{p}` is missing")
        for r in sorted(rows - set(paths)):
            fail("parameters", f"docs/user-guide.md, scene type '{t}': "
                 f"`{r}` is not a parameter of this type")


def check_references(root, files, fail):
    for f in files:
        path = os.path.join(root, f)
        try:
            with open(path, encoding="utf-8") as h:
                text = h.read()
        except (UnicodeDecodeError, OSError):
            continue
        for i, line in enumerate(text.splitlines(), 1):
            if SHARED in line:
                fail("references", f"{f}:{i} refers to {SHARED}, which is "
                     "outside the repository")


def main():
    args = [a for a in sys.argv[1:] if a != "--dem-only"]
    dem_only = len(args) < len(sys.argv) - 1
    if len(args) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    root, rockfill = args
    failures = []

    def fail(check, message):
        failures.append(f"check_docs: {check}: {message}")

    files = tracked_files(root)
    check_readme_length(root, fail)
    check_layout(root, files, fail)
    check_parameters(root, rockfill, dem_only, fail)
    check_references(root, files, fail)
    for f in failures:
        print(f)
    if failures:
        print(f"check_docs: {len(failures)} problem(s)")
        return 1
    print("check_docs: README length, layout table, user-guide parameters "
          "and references agree with the tree and the executable")
    return 0


if __name__ == "__main__":
    sys.exit(main())
