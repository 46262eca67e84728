#!/usr/bin/env python3
"""Checks that keep the documentation honest; prints every problem and exits 1 if there is one.

- README.md is a short guide: at most 300 lines (the depth lives in docs/).
- No file of `git ls-files` (tracked, or new and not ignored) cites a tracker issue by number ("issue 14", "issue #9", "issues 3-5"):
  a comment or a page says what the code does, or cites the paper.
- No tracked file cites a root-level document (`STYLE.md`, ...) that is not in the repository.
- Every relative markdown link in README.md, ARCHITECTURE.md and docs/*.md points to a file or
  folder that exists, and a `#anchor` in it to a heading of that page.
- Every repository path cited in a tracked text file (`crates/core/src/zmp.rs`, `models/h6/`: a
  path under a top-level folder of the repository, with a file extension or a trailing `/`)
  exists, from the root or from the citing file's folder; a folder the tools create and git
  ignores counts. Placeholders (`patterns/<robot>/`) are not paths and are skipped.

Usage: python3 scripts/check_docs.py [REPO]   (default: the repository this script is in)
"""

import pathlib
import re
import subprocess
import sys

README_MAX_LINES = 300

# "issue 14", "Issue #9", "issues 3-5", "issue 9's": a tracker citation, whatever the case.
ISSUE = re.compile(r"\bissues?\s*#?\s*\d+", re.IGNORECASE)
# A root-level document in capitals: STYLE.md, DESIGN.md, README.md, ARCHITECTURE.md.
ROOT_DOC = re.compile(r"(?<![\w./-])([A-Z][A-Z_]+\.md)\b")
# [text](target) and ![alt](target); the target up to the first space or closing parenthesis.
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
# Files whose text is read (the rest of `git ls-files` is data: libraries, logs, pictures).
TEXT = {".rs", ".py", ".pyi", ".toml", ".sh", ".md", ".txt", ".json", ".yml", ".yaml", ""}
# A path that looks like the repository's: under one of its top-level folders, with an
# extension or a trailing slash.
PATH_EXT = "rs|py|pyi|toml|md|sh|json|svg|txt|urdf|gmp|lock|csv|yml|yaml"


def tracked(repo):
    # Tracked files and new ones not yet added (but not ignored), so a page is checked before
    # its first commit.
    out = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                         cwd=repo, check=True, capture_output=True)
    return sorted({p for p in out.stdout.decode().split("\0") if p})


def text_files(repo, files):
    for rel in files:
        path = repo / rel
        if pathlib.PurePath(rel).suffix not in TEXT or not path.is_file():
            continue
        if rel.startswith(("fuzz/corpus/", "fuzz/artifacts/", "tests/golden/")):
            continue
        try:
            yield rel, path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue


def anchors(path):
    """The anchors of a markdown file's headings, as GitHub makes them: lower case, punctuation
    dropped, spaces to hyphens, a repeated heading numbered."""
    seen, out = {}, set()
    fence = False
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith("```"):
            fence = not fence
        m = None if fence else re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if m:
            slug = re.sub(r"[^\w\- ]", "", m.group(1).lower()).replace(" ", "-")
            n = seen.get(slug, 0)
            seen[slug] = n + 1
            out.add(slug if n == 0 else f"{slug}-{n}")
    return out


def cited_exists(repo, rel, target):
    """A cited path exists from the root or from the citing file's folder, or is a place the
    tools create and git ignores (`fuzz/artifacts/`)."""
    if (repo / target).exists() or (repo / rel).parent.joinpath(target).exists():
        return True
    return subprocess.run(["git", "check-ignore", "-q", target], cwd=repo).returncode == 0


def main():
    repo = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parent.parent).resolve()
    files = tracked(repo)
    top = sorted({f.split("/", 1)[0] for f in files if "/" in f})
    repo_path = re.compile(
        r"(?<![\w./-])((?:" + "|".join(re.escape(t) for t in top) + r")/[A-Za-z0-9_./-]*?"
        r"(?:\.(?:" + PATH_EXT + r")\b|/))(?![\w<*{-])"
    )
    problems = []

    readme = repo / "README.md"
    n = len(readme.read_text(encoding="utf-8").splitlines())
    if n > README_MAX_LINES:
        problems.append(f"README.md: {n} lines, more than {README_MAX_LINES} (move the depth to docs/)")

    docs = {"README.md", "ARCHITECTURE.md"} | {f for f in files if f.startswith("docs/") and f.endswith(".md")}
    for rel, text in text_files(repo, files):
        if rel == "scripts/check_docs.py":
            continue
        for no, line in enumerate(text.splitlines(), 1):
            for m in ISSUE.finditer(line):
                problems.append(f"{rel}:{no}: cites an issue ({m.group(0)!r}): say what the code does instead")
            for m in ROOT_DOC.finditer(line):
                if not (repo / m.group(1)).is_file():
                    problems.append(f"{rel}:{no}: cites {m.group(1)}, which is not in the repository")
            for m in repo_path.finditer(line):
                target = m.group(1).rstrip(".")
                if not cited_exists(repo, rel, target):
                    problems.append(f"{rel}:{no}: cites {target}, which does not exist")
            if rel in docs:
                for m in LINK.finditer(line):
                    target = m.group(1)
                    if re.match(r"^[a-z][a-z0-9+.-]*:", target) or target.startswith("#"):
                        continue
                    target, _, anchor = target.partition("#")
                    path = (repo / rel).parent.joinpath(target) if target else repo / rel
                    if not path.exists():
                        problems.append(f"{rel}:{no}: link to {target}, which does not exist")
                    elif anchor and path.suffix == ".md" and anchor not in anchors(path):
                        problems.append(f"{rel}:{no}: link to {target}#{anchor}: no such heading")

    for p in problems:
        print(p)
    if problems:
        print(f"check_docs: {len(problems)} problem(s)", file=sys.stderr)
        return 1
    print(f"check_docs: README.md {n} lines; issue citations, links and cited paths all fine")
    return 0


if __name__ == "__main__":
    sys.exit(main())
