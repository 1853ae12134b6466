"""Preparing a described hand: mjhand's own hand through its description gives the same
Kapandji and TOI JSON as its model (every target recomputed from the description's links)."""

import json

import pytest

from mjhand.hand.preparation import prepared
from mjhand.metrics.kapandji import run_kapandji, thumb_base_of
from mjhand.metrics.opposability import model_opposability, thumb_opposability
from mjhand.model.geometry import hand_geometry


@pytest.fixture(scope="module")
def child_through_description():
    return prepared("child_hand")


@pytest.fixture(scope="module")
def kapandji_both(default_kapandji, child_through_description):
    model = child_through_description.model
    by_description = run_kapandji(model, thumb_base=thumb_base_of(model))
    return default_kapandji, by_description


def test_the_child_hand_gives_the_same_kapandji_json_through_its_description(kapandji_both):
    """Every target recomputed from the description's links (not read from the model's
    sites) lands on the model's own, bit for bit, and so the whole JSON is the same.

    Mutation checked: the MCP target one radius * 1.01 out (mjhand.hand.sites.add_targets)
    changes the JSON (errors and poses of the four MCP targets).
    """
    by_spec, by_description = kapandji_both
    assert json.dumps(by_description.as_dict()) == json.dumps(by_spec.as_dict())
    assert by_spec.reached == 16


@pytest.fixture(scope="module")
def analytic_toi(spec):
    return thumb_opposability(hand_geometry(spec))


def test_the_child_hand_gives_the_same_toi_json_through_its_description(
    analytic_toi, child_through_description
):
    """The TOI read from the model (any hand) equals the analytic one (mjhand's spec).

    Mutation checked: the thumb ball one radius back along the link dropped (its centre on
    the tip) changes the volumes and the TOI.
    """
    analytic = analytic_toi
    from_model = model_opposability(child_through_description.model)
    assert json.dumps(from_model.as_dict()) == json.dumps(analytic.as_dict())
