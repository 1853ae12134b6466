"""The loaders a hand description may name: a hand file names a model, never code.

A description's ``source.loader`` is a name, looked up in two places and nowhere else:

- :data:`LOADERS`, the short list mjhand ships (one entry a loader: the module and function
  that build the model, and what to install when the module is missing);
- the ``mjhand.hands`` entry points of the installed packages (:data:`ENTRY_POINTS`):
  installing a package is its user's decision to trust it, reading a file is not.

A name found in neither is refused when the description is read, before anything is
imported (:func:`check_loader`); a ``module:function`` is not a name. A loader is called
with the description's ``source.args`` (TOML data: strings and numbers) and returns an
``mujoco.MjSpec`` (or a tuple whose first item is one).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from importlib.metadata import entry_points

ENTRY_POINTS = "mjhand.hands"
"""The entry point group under which an installed package registers its hand loaders."""


@dataclass(frozen=True)
class Loader:
    """A loader mjhand ships: ``module.function(*args)`` builds the model's ``MjSpec``."""

    module: str
    function: str
    install: str | None = None
    """What to run when ``module`` is missing (None: it ships with mjhand)."""


LOADERS: dict[str, Loader] = {
    # mjhand's own hands from a built-in spec's name or a spec TOML (child_hand.toml).
    "mjhand": Loader("mjhand.hand.own", "spec_model"),
    # MyoSuite's models, MyoHand among them (myohand.toml).
    "myo_sim": Loader("myo_sim", "load_spec", "pip install 'mjhand[human]'"),
    # The Shadow hand of Adroit, from gymnasium-robotics' assets (adroit.toml).
    "adroit": Loader("mjhand.hand.robots", "adroit_spec", "pip install 'mjhand[robots]'"),
}
"""The named loaders mjhand ships, by the name a description gives as ``source.loader``;
a new one is one entry here."""


def installed_loaders() -> dict:
    """The ``mjhand.hands`` entry points of the installed packages, by name (none loaded)."""
    return {ep.name: ep for ep in entry_points(group=ENTRY_POINTS)}


def accepted_loaders() -> str:
    """The loader names accepted, in words, for an error message."""
    installed = sorted(set(installed_loaders()) - set(LOADERS))
    return (
        f"a loader mjhand ships ({', '.join(LOADERS)}) or one an installed package registers "
        f"under the {ENTRY_POINTS} entry points ({', '.join(installed) or 'none installed'})"
    )


def check_loader(name: str) -> str | None:
    """Why ``name`` is not a loader a description may name; None when it is one. Imports
    nothing."""
    if name in LOADERS or name in installed_loaders():
        return None
    if ":" in name:
        return (
            "names code (module:function), and a hand file runs none; accepted: "
            + accepted_loaders()
        )
    return "no such loader; accepted: " + accepted_loaders()


class MissingModule(Exception):
    """A shipped loader's module is not installed; ``install`` says how to get it."""

    def __init__(self, module: str, install: str | None):
        super().__init__(module)
        self.module = module
        self.install = install


def loader_function(name: str) -> Callable:
    """The function of the loader ``name`` (checked by :func:`check_loader`), imported now.

    Raises :class:`MissingModule` when a shipped loader's module is not installed, and
    ``LookupError`` for a name that is no loader (or a module without its function).
    """
    shipped = LOADERS.get(name)
    if shipped is None:
        installed = installed_loaders()
        if name not in installed:
            raise LookupError(check_loader(name))
        return installed[name].load()
    try:
        module = importlib.import_module(shipped.module)
    except ImportError:
        raise MissingModule(shipped.module, shipped.install) from None
    function = getattr(module, shipped.function, None)
    if not callable(function):
        raise LookupError(f"{shipped.module} has no function {shipped.function}")
    return function
