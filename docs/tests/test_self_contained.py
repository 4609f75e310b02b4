"""The repository stands alone: no code or page cites a file that users do not have (the paper's
notes live outside the repository; the book restates them), and the licences Cargo declares are
in the tree."""

import os
import re
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# Files outside the repository that the project was written from.
OUTSIDE = re.compile(r"NOTES\.md|shared/paper|\.\./shared/")
# History may name them; it describes how the code came to be, not where to read.
HISTORY = {"CHANGELOG.md"}


def _tracked():
    out = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout
    return [p for p in out.splitlines() if p not in HISTORY and os.path.isfile(os.path.join(ROOT, p))]


def test_no_file_cites_a_file_outside_the_repository():
    hits = []
    for path in _tracked():
        if path == "docs/tests/test_self_contained.py":
            continue
        try:
            with open(os.path.join(ROOT, path), encoding="utf-8") as f:
                text = f.read()
        except UnicodeDecodeError:
            continue  # binary
        for n, line in enumerate(text.splitlines(), 1):
            if OUTSIDE.search(line):
                hits.append(f"{path}:{n}: {line.strip()}")
    assert hits == [], "cites a file outside the repository:\n" + "\n".join(hits)


def test_the_declared_licences_are_in_the_tree():
    with open(os.path.join(ROOT, "Cargo.toml")) as f:
        declared = re.search(r'^license = "(.*)"', f.read(), re.M).group(1)
    assert declared == "MIT OR Apache-2.0"
    with open(os.path.join(ROOT, "LICENSE-MIT")) as f:
        assert "Permission is hereby granted, free of charge" in f.read()
    with open(os.path.join(ROOT, "LICENSE-APACHE")) as f:
        assert "Apache License\n                        Version 2.0" in f.read()
