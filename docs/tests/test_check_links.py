"""The book's link check: it passes on the book, and fails on each kind of broken link."""

import importlib.util
import os
import subprocess
import sys

import pytest

DOCS = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# docs/check_links.py is a script beside the book, loaded from its file.
_spec = importlib.util.spec_from_file_location("check_links", os.path.join(DOCS, "check_links.py"))
check_links = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(check_links)


def book(tmp_path, pages):
    src = tmp_path / "src"
    for name, text in pages.items():
        (src / name).parent.mkdir(parents=True, exist_ok=True)
        (src / name).write_text(text)
    return src


GOOD = {
    "SUMMARY.md": "# Summary\n\n- [A](a.md)\n- [B](sub/b.md)\n",
    "a.md": "# Chapter A\n\n## The `x` loop: 1/J (pitch)\n\n## Repeat\n\n## Repeat\n\n"
    "See [B](sub/b.md#far-section), [here](#the-x-loop-1j-pitch), [again](#repeat-1), "
    "![pic](images/p.svg), <img src=\"images/p.svg\"> and [out](https://example.org/x.md).\n\n"
    "```sh\n[not a link](missing.md)\n```\n\nAnd `[nor this](missing.md)`.\n",
    "sub/b.md": "# B\n\n## Far section\n\nBack to [A](../a.md#chapter-a).\n",
    "images/p.svg": "<svg/>",
}


def test_a_sound_book_passes(tmp_path):
    assert check_links.check(book(tmp_path, GOOD)) == []


@pytest.mark.parametrize(
    "link, problem",
    [
        ("[x](missing.md)", "no such file"),
        ("[x](sub/b.md#no-such-heading)", "no heading with id 'no-such-heading'"),
        ("[x](#nowhere)", "no heading with id 'nowhere'"),
        ("![x](images/missing.png)", "no such file"),
        ("<a href=\"sub/c.md\">x</a>", "no such file"),
        ("[x](../../README.md)", "leaves the book's sources"),
        ("[x](/abs.md)", "an absolute path"),
    ],
)
def test_a_broken_link_fails(tmp_path, link, problem):
    pages = dict(GOOD, **{"a.md": GOOD["a.md"] + f"\nBroken: {link}\n"})
    problems = check_links.check(book(tmp_path, pages))
    assert len(problems) == 1 and problem in problems[0] and problems[0].startswith("a.md:"), problems


def test_the_command_fails_with_status_1_naming_the_link(tmp_path):
    src = book(tmp_path, dict(GOOD, **{"sub/b.md": "# B\n\n[gone](../gone.md)\n"}))
    p = subprocess.run([sys.executable, os.path.join(DOCS, "check_links.py"), str(src)], capture_output=True, text=True)
    assert p.returncode == 1 and "sub/b.md:3: '../gone.md': no such file" in p.stdout, p.stdout


def test_the_book_itself_passes():
    assert check_links.check(os.path.join(DOCS, "src")) == []
