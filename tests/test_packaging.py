"""The package as installed: every module folder is listed for setuptools, and the shipped
data is found through :mod:`mjhand.data` alone."""

import tomllib
from pathlib import Path

from mjhand import data as shipped

REPO = Path(__file__).resolve().parents[1]


def test_every_package_folder_is_installed():
    """A subpackage left out of pyproject's list would import from a checkout and fail once
    installed. Mutation checked: dropping ``mjhand.data`` from the list fails here."""
    listed = set(
        tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"]
    )
    on_disk = {
        ".".join(p.parent.relative_to(REPO).parts) for p in (REPO / "mjhand").rglob("__init__.py")
    }
    assert on_disk <= listed, sorted(on_disk - listed)
    assert listed - on_disk == {"mjhand.data.gestures", "mjhand.data.gestures.sequences"}


def test_shipped_data_is_found_one_way():
    """Each kind lists its files and reads them; the gesture library is the repo's own."""
    assert shipped.names("specs") == ["child_hand"]
    assert shipped.names("hands") == ["child_hand", "myohand"]
    assert {"can", "phone"} <= set(shipped.names("grasps"))
    assert "can" in shipped.names("objects")
    assert shipped.names("spaces") == ["default"]
    assert shipped.folder("gestures") == REPO / "gestures"
    assert "pointing" in shipped.names("gestures")
    assert shipped.read("specs", "child_hand").startswith("#")
