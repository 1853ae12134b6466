"""The Kapandji verification task: a base with no home pose fails it with a note."""

from mjhand.metrics.kapandji_results import KapandjiSettings
from mjhand.names import TARGETS
from mjhand.search import Row, VerifyTask, verify_task
from mjhand.spec import ThumbBase


def test_a_base_with_no_home_pose_fails_with_the_note(spec):
    """The README's base (20, 8, -12) mm, 40 deg: the thumb's metacarpal blocks the fist, the
    model has no home pose, and the verification fails it with the note ``no home pose``
    without running a target (so it spends no budget).

    Mutation checked: ``verify_task`` catching ``RuntimeError`` instead of ``ModelError`` lets
    the error through and fails this test.
    """
    base = ThumbBase(20.0, 8.0, -12.0, 40.0)
    check = VerifyTask(0, spec, base, KapandjiSettings(), TARGETS, None)
    k, verification = verify_task(check)
    assert k == 0 and verification == {
        "checked": 0,
        "reached": 0,
        "passed": False,
        "note": "no home pose",
    }
    row = Row(20.0, 8.0, -12.0, 40.0)
    row.record(verification)
    assert (row.status, row.note) == ("fail", "no home pose")


def test_a_model_fault_is_no_verdict_on_the_base(spec, monkeypatch):
    """A model that does not compile goes up as its own error; only "no home pose" fails a
    base. Mutation checked: ``except ModelError`` (as it was) records it as "no home pose"."""
    import pytest

    from mjhand.errors import ModelError
    from mjhand.search import task

    def broken(spec):
        raise ModelError("hand.xml: does not compile")

    monkeypatch.setattr(task, "build_model", broken)
    check = VerifyTask(0, spec, ThumbBase(12.0, 2.0, -5.0, 45.0), KapandjiSettings(), TARGETS, None)
    with pytest.raises(ModelError, match="does not compile"):
        verify_task(check)
