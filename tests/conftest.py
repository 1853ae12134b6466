"""Shared fixtures. The GL back end is chosen before mujoco is first imported."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from pathlib import Path

import mujoco
import pytest

from mjhand.model import HandModel, build_model
from mjhand.spec import HandSpec, default_spec

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def spec() -> HandSpec:
    return default_spec()


@pytest.fixture(scope="session")
def hand(spec: HandSpec) -> HandModel:
    return build_model(spec)


@pytest.fixture(scope="session")
def scene_model(hand: HandModel) -> mujoco.MjModel:
    return hand.compile(scene=True)


@pytest.fixture()
def home_data(scene_model: mujoco.MjModel) -> mujoco.MjData:
    data = mujoco.MjData(scene_model)
    mujoco.mj_resetDataKeyframe(scene_model, data, scene_model.key("home").id)
    mujoco.mj_forward(scene_model, data)
    return data


def run_cli(argv: list[str], capsys) -> tuple[int, str]:
    """Run the mjhand CLI in-process: (exit status, stderr), argparse exits included."""
    from mjhand.cli import main

    try:
        status = main(argv)
    except SystemExit as exit_:
        status = exit_.code
    return status, capsys.readouterr().err
