"""docs/cli.md is the parser's own help, every command and subcommand."""

from mjhand.cli.reference import markdown
from tests.conftest import REPO


def test_the_command_reference_is_the_parsers_help():
    """Mutation checked: a flag's help text changed in mjhand/cli/parsers.py fails here until
    the page is regenerated (``python -m mjhand.cli.reference > docs/cli.md``)."""
    page = (REPO / "docs" / "cli.md").read_text()
    assert page == markdown(), "docs/cli.md drifted: python -m mjhand.cli.reference > docs/cli.md"
    for command in ("build", "render", "kapandji", "toi", "compare", "design", "place"):
        assert f"## `mjhand {command}`" in page
    assert "## `mjhand gesture check`" in page and "## `mjhand search`" in page
