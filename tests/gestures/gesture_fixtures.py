"""What the gesture tests share: the gesture files, and the solver and the library on the
default hand.

Imported as ``gesture_fixtures`` (the test modules' own folder is on the path); the fixtures
are imported by name into the test modules that use them.
"""

import pytest

from mjhand.gestures.library import load_library
from mjhand.gestures.solver import GestureSolver
from tests.conftest import REPO

GESTURE_FILES = sorted((REPO / "gestures").glob("*.toml"))


@pytest.fixture(scope="module")
def solver(scene_model):
    return GestureSolver(scene_model)


@pytest.fixture(scope="module")
def library(scene_model):
    return load_library(scene_model)
