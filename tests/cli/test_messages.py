"""The messages a new user meets, in their words: the flag they typed, the command they
ran, the closest flag when one is misspelt, what was (not) written, and help without markup."""

import pytest

from tests.conftest import REPO, one_line, run_cli, tree


def _refused(argv, capsys) -> str:
    status, err = run_cli(argv, capsys)
    assert status == 2, err
    one_line(err)
    return err


def test_a_misspelt_flag_names_the_command_and_the_close_flag(capsys):
    """It said "mjhand: error: unrecognized arguments", no hint, the wrong command."""
    err = _refused(["kapandji", "--thumbbase", "12", "2", "-5", "45"], capsys)
    assert err == (
        "mjhand kapandji: error: unrecognized arguments: --thumbbase 12 2 -5 45 "
        "(did you mean --thumb-base?)\n"
    )
    err = _refused(["gesture", "check", "--alll"], capsys)
    assert err == (
        "mjhand gesture check: error: unrecognized arguments: --alll (did you mean --all?)\n"
    )
    err = _refused(["toi", "--zzz"], capsys)
    assert err == "mjhand toi: error: unrecognized arguments: --zzz; see mjhand toi --help\n"


def test_a_bad_size_names_the_flag_typed(capsys):
    """It said ``length_mm = -190.0``."""
    err = _refused(["place", "--length", "-190", "--breadth", "85"], capsys)
    assert err.startswith("mjhand place: error: argument --length: -190: out of range; accepted:")
    assert "length_mm" not in err


def test_the_optimisers_unknown_target_is_one_line(capsys):
    """It ended in a ValueError traceback from ``TARGETS.index``."""
    err = _refused(["search", "--method", "de", "--target", "typo"], capsys)
    assert "argument --target: typo: no such Kapandji target; accepted: index_mcp" in err


def test_exact_with_de_is_refused_before_the_output_folder(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    err = _refused(["search", "--method", "de", "--exact"], capsys)
    assert "--exact: accepted only with --method grid" in err
    assert tree(tmp_path) == set()


@pytest.mark.parametrize("json", [False, True])
def test_place_without_out_says_it_wrote_nothing(child, tmp_path, monkeypatch, capfd, json):
    import mjhand.placement
    from mjhand.cli import main

    monkeypatch.setattr(mjhand.placement, "place_fingers", lambda *a, **k: child)
    monkeypatch.chdir(tmp_path)
    assert main(["place", "--length", "127.5", "--breadth", "63.2", *(["--json"] * json)]) == 0
    out, err = capfd.readouterr()
    note = "no spec written: give --out FILE.toml to write one\n"
    assert (err if json else out).endswith(note)
    assert tree(tmp_path) == set()


def test_help_points_to_pages_that_exist_and_has_no_markup(capsys):
    from mjhand.cli import build_parser
    from mjhand.cli.reference import markdown

    page = markdown()
    assert "design-method.md" not in page and "``" not in page.replace("```", "")
    assert "docs/design.md, 'Finger placement'" in " ".join(page.split())
    assert "## Finger placement" in (REPO / "docs" / "design.md").read_text()
    assert build_parser().description.startswith("Simulate and validate")
