"""The described hand's model as an editable ``MjSpec``, and compiling it.

The model comes from the description's ``source``: an MJCF file (or a model folder's
``scene.xml``), or a named loader (:mod:`mjhand.hand.loaders`: one mjhand ships, or one an
installed package registers) returning an ``mujoco.MjSpec``; a shipped loader whose module
is missing says how to install it. MuJoCo's warnings are silenced while a loader builds or a
spec compiles; every failure is one line (:class:`mjhand.errors.HandError`).
"""

from __future__ import annotations

import contextlib
import logging
import warnings

import mujoco

from mjhand.errors import HandError
from mjhand.hand.description import HandDescription
from mjhand.hand.loaders import MissingModule, loader_function


def load_mjspec(description: HandDescription) -> mujoco.MjSpec:
    """The description's model as an editable ``MjSpec`` (its file, or its loader's)."""
    d = description
    where = f"hand description {d.source}: source"
    if d.model is not None:
        if not d.model.is_file():
            raise HandError(f"{where}.model = {str(d.model)!r}: no such file")
        try:
            return mujoco.MjSpec.from_file(str(d.model))
        except ValueError as exc:
            raise HandError(f"{where}.model {d.model}: does not load: {one_line(exc)}") from None
    assert d.loader is not None  # a description's source is a model file or a loader
    try:
        function = loader_function(d.loader)
    except MissingModule as exc:
        hint = f"; install it: {exc.install}" if exc.install else ""
        raise HandError(
            f"hand {d.name!r} needs the Python module {exc.module!r}, not installed{hint}"
        ) from None
    except Exception as exc:  # an installed package's entry point that does not load
        raise HandError(
            f"{where}.loader = {d.loader!r} does not load: {type(exc).__name__}: {one_line(exc)}"
        ) from None
    with quiet():
        try:
            result = function(*d.args)
        except Exception as exc:  # a third-party loader: any failure is the source's
            raise HandError(
                f"{where}.loader = {d.loader!r} failed: {type(exc).__name__}: {one_line(exc)}"
            ) from None
    if isinstance(result, tuple) and result:
        result = result[0]
    if not isinstance(result, mujoco.MjSpec):
        raise HandError(
            f"{where}.loader = {d.loader!r} returned {type(result).__name__}; accepted: a "
            "function returning an mujoco.MjSpec (mjhand adds its sites before compiling)"
        )
    return result


def compile_spec(spec: mujoco.MjSpec, where: str) -> mujoco.MjModel:
    """``spec.compile()`` without MuJoCo's warnings; a failure is one line naming ``where``."""
    try:
        with quiet():
            return spec.compile()
    except ValueError as exc:
        raise HandError(f"{where}: the model does not compile: {one_line(exc)}") from None


@contextlib.contextmanager
def quiet():
    """No MuJoCo warning while a loader builds or a spec compiles (myo-sim's "Attaching a
    spec with an empty prefix" on every compile, through Python warnings, absl logging and
    MuJoCo's own handler)."""
    logger = logging.getLogger("absl")
    level = logger.level
    handler = mujoco.get_mju_user_warning()
    logger.setLevel(logging.ERROR)
    # Else MuJoCo prints it and appends it to MUJOCO_LOG.TXT in the working folder.
    mujoco.set_mju_user_warning(_ignore)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            yield
    finally:
        mujoco.set_mju_user_warning(handler)
        logger.setLevel(level)


def _ignore(message: str) -> None:
    pass


def one_line(exc: Exception) -> str:
    """An exception's message on one line (MuJoCo's span several)."""
    return " ".join(str(exc).split())
