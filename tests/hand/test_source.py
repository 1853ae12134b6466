"""A description's source: a loader whose module is missing says how to install it."""

from mjhand.hand.own import description_text

from conftest import REPO, run_cli

CHILD = REPO / "models" / "child_hand"


def test_a_missing_loader_module_says_how_to_install_it(tmp_path, capsys):
    text = description_text("child_hand", str(CHILD / "scene.xml"))
    old = f'model = "{CHILD / "scene.xml"}"'
    assert old in text
    text = text.replace(
        old, 'loader = "no_such_module_q:load"\ninstall = "pip install \'mjhand[human]\'"'
    )
    path = tmp_path / "hand.toml"
    path.write_text(text)
    status, err = run_cli(["toi", "--hand", str(path)], capsys)
    assert status == 2
    assert err.count("\n") == 1
    assert "no_such_module_q" in err and "pip install 'mjhand[human]'" in err
