#!/usr/bin/env python3
"""Every path a document cites exists: the relative links of README.md, docs/*.md and the READMEs
under bench/ (bench/results/ is a record of past runs and is not checked), and every backticked
path that starts with a source folder of the repository (common/, server/, bench/, ...).
Build outputs (build/...) and URLs are not checked. Exit 1 with one line per broken citation."""
import pathlib
import re
import sys

ROOT = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parents[2])
FOLDERS = ("common/", "idl/", "wire/", "client/", "server/", "cli/", "ompl/", "python/", "tests/", "bench/",
           "docs/", "examples/", "scripts/", "docker/", "cmake/", ".ci/")
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
TICK = re.compile(r"`([^`\n]+)`")


def documents():
    yield ROOT / "README.md"
    yield from sorted((ROOT / "docs").glob("*.md"))
    for p in sorted((ROOT / "bench").rglob("README.md")):
        if "results" not in p.relative_to(ROOT).parts:
            yield p


def cited_paths(text):
    """(path, kind) pairs: links relative to the document, backticked paths relative to the root."""
    for m in LINK.finditer(text):
        target = m.group(1).split("#", 1)[0]
        if target and not re.match(r"^[a-z]+:", target):
            yield target, "link"
    for m in TICK.finditer(text):
        for word in m.group(1).split():
            word = word.strip("\"'(),;:")
            if word.startswith(FOLDERS) and not any(c in word for c in "*<>{}$|[]"):
                yield word.split("#", 1)[0], "path"


def main():
    broken = []
    count = 0
    for doc in documents():
        if not doc.exists():
            broken.append(f"{doc.relative_to(ROOT)}: missing")
            continue
        text = doc.read_text(encoding="utf-8")
        # Code blocks hold commands whose arguments are outputs (path.txt, -o plan.png): only
        # backticked spans and links outside them are citations.
        prose = re.sub(r"```.*?```", "", text, flags=re.S)
        for path, kind in cited_paths(prose):
            count += 1
            base = doc.parent if kind == "link" else ROOT
            target = (base / path.rstrip(":")).resolve()
            if not target.exists():
                broken.append(f"{doc.relative_to(ROOT)}: {kind} '{path}' does not exist")
    for line in broken:
        print(line)
    print(f"checked {count} citations in README.md, docs/ and bench/**/README.md: {len(broken)} broken")
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main())
