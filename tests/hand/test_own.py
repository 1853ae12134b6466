"""mjhand's own hands as descriptions: the committed model folder's hand.toml."""

from mjhand.hand.own import description_text
from mjhand.hand.preparation import prepared
from tests.conftest import REPO

CHILD = REPO / "models" / "child_hand"


def test_build_writes_the_description_beside_the_model():
    """The committed model folder's hand.toml is the one ``mjhand build`` writes."""
    assert (CHILD / "hand.toml").read_text() == description_text("child_hand", "scene.xml")
    hand = prepared(CHILD)
    assert hand.name == "child_hand"
    assert hand.model.nq == 16
