"""mjhand: MuJoCo simulation and validation suite for anthropomorphic robot hands.

The package follows the design method's pipeline (ARCHITECTURE.md): a hand spec
(:mod:`mjhand.spec`), finger placement (:mod:`mjhand.placement`), the model
(:mod:`mjhand.model`), the method's measures (:mod:`mjhand.metrics`: the Kapandji test and
the Thumb Opposability Index), the thumb-base search (:mod:`mjhand.search`), gestures
(:mod:`mjhand.gestures`), grasps (:mod:`mjhand.grasp`), any described hand
(:mod:`mjhand.hand`), and the whole method with its report (:mod:`mjhand.design`,
:mod:`mjhand.report`). ``__all__`` lists the names most work starts from.
"""

import os

# The GL back end must be chosen before mujoco is first imported; respect the user's choice.
os.environ.setdefault("MUJOCO_GL", "egl")
# One BLAS thread, set before numpy is first imported: the last bits of a large matrix
# product depend on BLAS's thread count, and the pinch solver's optimum is flat along the
# pinch family (mjhand.grasp.pinch.precision), so another thread count can give another pose
# (the pen's tripod moved 2.4 deg). mjhand runs its parallel work in processes and threads of
# its own.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

__version__ = "0.1.0"

# The public API, imported on first use (PEP 562): ``import mjhand`` stays light, so a
# command that only checks its input or its output folder answers at once.
_API = {
    # errors
    "MjhandError": "mjhand.errors",
    "SpecError": "mjhand.errors",
    "ModelError": "mjhand.errors",
    "HomePoseError": "mjhand.errors",
    # the spec
    "HandSpec": "mjhand.spec",
    "default_spec": "mjhand.spec",
    "load_hand_spec": "mjhand.spec",
    "parse_spec": "mjhand.spec",
    # finger placement
    "place_fingers": "mjhand.placement",
    # the model
    "hand_geometry": "mjhand.model.geometry",
    "build_model": "mjhand.model",
    "HandModel": "mjhand.model",
    "sample_configurations": "mjhand.model.kinematics",
    "site_positions": "mjhand.model.kinematics",
    "build_model_dir": "mjhand.build",
    # the method's measures
    "run_kapandji": "mjhand.metrics.kapandji",
    "thumb_opposability": "mjhand.metrics.opposability",
    # the thumb-base search
    "SearchSpace": "mjhand.search",
    "default_space": "mjhand.search",
    "load_space": "mjhand.search",
    "run_search": "mjhand.search",
    # gestures and grasps
    "GestureSolver": "mjhand.gestures",
    "load_library": "mjhand.gestures",
    "load_scenario": "mjhand.grasp",
    "check_grasp": "mjhand.grasp",
    "run_grasps": "mjhand.grasp",
    # any hand
    "prepared": "mjhand.hand",
    # rendering
    "Renderer": "mjhand.render",
    "write_png": "mjhand.render",
    "write_video": "mjhand.render",
    # the whole method
    "DesignOptions": "mjhand.design",
    "run_design": "mjhand.design",
}
__all__ = ["__version__", *_API]


def __getattr__(name: str):
    if name in _API:
        import importlib

        value = getattr(importlib.import_module(_API[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'mjhand' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *_API})
