"""mjhand: MuJoCo simulation and validation suite for anthropomorphic robot hands."""

import os

# The GL back end must be chosen before mujoco is first imported; respect the user's choice.
os.environ.setdefault("MUJOCO_GL", "egl")

__version__ = "0.1.0"
