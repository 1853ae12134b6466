"""The data shipped with mjhand, found one way: ``names(kind)``, ``path(kind, name)`` and
``read(kind, name)``.

| kind | what | file |
|---|---|---|
| ``specs`` | hand specs (the default child hand) | ``<name>.toml`` |
| ``spaces`` | thumb-base search spaces | ``<name>.toml`` |
| ``hands`` | hand descriptions (MyoHand, the child hand) | ``<name>.toml`` |
| ``grasps`` | grasp scenarios | ``<name>.toml`` |
| ``objects`` | the objects grasped, as MJCF | ``<name>.xml`` |
| ``gestures`` | the gesture library and its ``sequences/`` | ``<name>.toml`` |
| ``templates`` | the report's HTML, the model card (:mod:`mjhand.templating`) | ``<path>.j2`` |
| ``notes`` | a shipped spec's design notes, in its model card | ``<spec name>.md`` |

The gesture library is the repo's top-level ``gestures/``, installed as
``mjhand/data/gestures``; run from a source checkout it is read where it stands.
"""

from __future__ import annotations

from pathlib import Path

SUFFIX = {
    "specs": ".toml",
    "spaces": ".toml",
    "hands": ".toml",
    "grasps": ".toml",
    "objects": ".xml",
    "gestures": ".toml",
    "templates": ".j2",
    "notes": ".md",
}
"""The file suffix of each kind of data (the kinds are its keys)."""
_HERE = Path(__file__).resolve().parent


def folder(kind: str) -> Path:
    """The folder holding the data of ``kind`` (one of :data:`SUFFIX`)."""
    if kind not in SUFFIX:
        raise ValueError(f"data kind {kind!r} does not exist; accepted: {', '.join(SUFFIX)}")
    here = _HERE / kind
    if kind == "gestures" and not here.is_dir():
        return _HERE.parent.parent / "gestures"
    return here


NESTED = frozenset({"templates"})
"""The kinds whose names are paths within their folder (``report/page.html``)."""


def names(kind: str) -> list[str]:
    """The names of the shipped data of ``kind``, sorted."""
    here = folder(kind)
    suffix = SUFFIX[kind]
    found = here.rglob(f"*{suffix}") if kind in NESTED else here.glob(f"*{suffix}")
    return sorted(p.relative_to(here).as_posix().removesuffix(suffix) for p in found)


def path(kind: str, name: str) -> Path:
    """The file of the shipped ``name`` of ``kind`` (it may not exist: check ``names``)."""
    return folder(kind) / f"{name}{SUFFIX[kind]}"


def read(kind: str, name: str) -> str:
    """The UTF-8 text of the shipped ``name`` of ``kind``."""
    return path(kind, name).read_text(encoding="utf-8")
