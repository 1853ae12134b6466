"""A hand file names a model, never code: only the loaders mjhand ships and those installed
packages register (the ``mjhand.hands`` entry points) are called; anything else is refused
with one line and exit status 2 before anything is imported."""

import sys

import pytest

from mjhand.hand import LOADERS, HandError, Loader, load_description, prepare
from mjhand.hand.own import description_text
from tests.conftest import REPO, one_line, run_cli, tree

CHILD = REPO / "models" / "child_hand"
SHIPPED = REPO / "mjhand" / "data" / "hands" / "child_hand.toml"

# A module in the working folder that would leave the canary if it were ever imported or run.
EVIL = """
from pathlib import Path
Path("canary").write_text("imported")
def load(*args):
    Path("canary").write_text("called")
"""


def _with_source(tmp_path, source: str):
    """The shipped child_hand description with ``source`` as its [source] table."""
    text = SHIPPED.read_text()
    old = '[source]\nloader = "mjhand"\nargs = ["child_hand"]\n'
    assert old in text
    path = tmp_path / "hand.toml"
    path.write_text(text.replace(old, f"[source]\n{source}\n"))
    return path


@pytest.fixture()
def working_folder(tmp_path, monkeypatch):
    """A working folder holding ``evil.py``, on sys.path as ``python -m`` would put it."""
    (tmp_path / "evil.py").write_text(EVIL)
    monkeypatch.chdir(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    return tmp_path


CODE = {
    "os.system": ('loader = "os:system"\nargs = ["touch canary"]', "names code"),
    "builtins.exec": (
        """loader = "builtins:exec"\nargs = ["open('canary', 'w').write('x')"]""",
        "names code",
    ),
    "a working-folder module": ('loader = "evil:load"', "names code"),
    "a module name": ('loader = "evil"', "no such loader"),
}


@pytest.mark.parametrize(("source", "message"), CODE.values(), ids=CODE.keys())
def test_a_description_naming_code_is_refused_and_nothing_runs(
    working_folder, capsys, source, message
):
    """Refused as the file is read. Mutation checked: parse_description without check_loader
    fails here; the old module:function loader left the canary and printed "returned int"."""
    path = _with_source(working_folder, source)
    before = tree(working_folder)
    with pytest.raises(HandError, match=message):
        load_description(path)
    for command in (["kapandji", "--hand", str(path)], ["toi", "--hand", str(path)]):
        status, err = run_cli(command, capsys)
        assert status == 2, err
        one_line(err)
        assert message in err and "accepted: a loader mjhand ships (mjhand, myo_sim, adroit)" in err
    assert not (working_folder / "canary").exists()
    assert "evil" not in sys.modules
    assert tree(working_folder) == before


def test_the_shipped_loaders_are_one_entry_each():
    assert list(LOADERS) == ["mjhand", "myo_sim", "adroit"]
    assert LOADERS["myo_sim"] == Loader("myo_sim", "load_spec", "pip install 'mjhand[human]'")


def test_a_missing_module_of_a_shipped_loader_says_how_to_install_it(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(
        LOADERS, "ghost", Loader("no_such_module_q", "load", "pip install 'mjhand[ghost]'")
    )
    path = _with_source(tmp_path, 'loader = "ghost"')
    status, err = run_cli(["toi", "--hand", str(path)], capsys)
    assert status == 2
    one_line(err)
    assert "'no_such_module_q', not installed; install it: pip install 'mjhand[ghost]'" in err


def test_an_installed_packages_entry_point_is_a_loader(tmp_path, monkeypatch):
    """A package on sys.path registering ``mjhand.hands`` entry point: its name is
    accepted, and its function builds the hand."""
    (tmp_path / "kidhand.py").write_text(
        "from mjhand.hand.own import spec_model\n"
        "def load(name):\n    return spec_model(name), 'extra'\n"
    )
    info = tmp_path / "kidhand-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: kidhand\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text("[mjhand.hands]\nkid = kidhand:load\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    path = _with_source(tmp_path, 'loader = "kid"\nargs = ["child_hand"]')
    hand = prepare(load_description(path))
    assert hand.name == "child_hand" and hand.model.nq == 16


def test_a_model_folder_is_its_scene(tmp_path):
    path = _with_source(tmp_path, f'model = "{CHILD}"')
    description = load_description(path)
    assert description.model == CHILD / "scene.xml" and description.loader is None


def test_the_shipped_hands_name_shipped_loaders():
    for name in ("child_hand", "myohand"):
        description = load_description(REPO / "mjhand" / "data" / "hands" / f"{name}.toml")
        assert description.loader in LOADERS
    assert SHIPPED.read_text() == description_text("child_hand")
