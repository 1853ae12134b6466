"""mjhand: MuJoCo simulation and validation suite for anthropomorphic robot hands."""

import os

# The GL back end must be chosen before mujoco is first imported; respect the user's choice.
os.environ.setdefault("MUJOCO_GL", "egl")
# One BLAS thread, set before numpy is first imported: the last bits of a large matrix
# product depend on BLAS's thread count, and the pinch solver's optimum is flat along the
# pinch family (mjhand.pinch), so another thread count can give another pose (the pen's
# tripod moved 2.4 deg). mjhand runs its parallel work in processes and threads of its own.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

__version__ = "0.1.0"
