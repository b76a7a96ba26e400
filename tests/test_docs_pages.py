"""The front door and the manual (issue 23): a short README, a page per command, in the nav."""

from __future__ import annotations

import re
from pathlib import Path

from friwalk_verify import cli

ROOT = Path(__file__).resolve().parent.parent

#: The page that documents each command (the guide, or a topic page for ``schema``).
PAGES = {"derive": "guide/derivations.md", "check": "guide/check.md",
         "simulate": "guide/simulate.md", "optimal": "guide/optimal.md",
         "compare": "guide/optimal.md", "synthesize": "guide/optimal.md",
         "figures": "guide/figures.md", "brakes": "guide/brakes.md", "ci": "guide/ci.md",
         "sweep": "guide/sweep.md", "robustness": "guide/robustness.md", "schema": "schema.md",
         "design": "guide/design.md"}


def test_the_readme_is_short_and_links_every_page() -> None:
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert len(readme.splitlines()) <= 200
    for page in {*PAGES.values(), "tutorial.md", "findings.md", "conventions.md"}:
        assert f"(docs/{page})" in readme, page


def test_every_command_has_a_page_in_the_nav() -> None:
    nav = (ROOT / "mkdocs.yml").read_text(encoding="utf-8").split("\nnav:", 1)[1].split(
        "\nmarkdown_extensions:", 1)[0]
    for name in cli.COMMANDS:
        page = PAGES.get(name)
        assert page is not None, f"friwalk-verify {name} has no documentation page"
        text = (ROOT / "docs" / page).read_text(encoding="utf-8")
        assert re.search(rf"friwalk-verify {name}\b", text), (name, page)
        assert page in nav, f"{page} is not in the mkdocs nav"
    for page in sorted((ROOT / "docs" / "guide").glob("*.md")):
        assert f"guide/{page.name}" in nav, f"{page.name} is not in the mkdocs nav"
    assert "tutorial.md" in nav
