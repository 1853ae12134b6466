"""The section "Grasps": a row per scenario, then each one's image, forces per chain, minimal
torques and MuJoCo warnings (template ``report/grasps.html``)."""

from __future__ import annotations

from typing import Any

from mjhand.report.page import MISSING, Key, Page

_ROW_FIELDS = {
    "object": "object",
    "design_goal": "design_goal",
    "passed": "passed",
    "held": "held",
    "max_slip_mm": "max_slip_mm",
    "max_slip_deg": "max_slip_deg",
    "final_slip_mm": "final_slip_mm",
    "contacts": "contacts",
    "normal_force_n": "normal_force_n",
    "epsilon_l1": "quality.epsilon_l1",
    "epsilon_linf": "quality.epsilon_linf",
    "volume": "quality.volume",
    "min_force_scale": "min_force_scale",
}
"""A grasp's row of the table: context name -> dotted path within the grasp."""

FORCES = "per_chain_force_n"
"""The grasp's entry of the normal force [N] per chain (the chains' table)."""

CONTACTS = "per_chain_contacts"
"""The grasp's entry of the contacts per chain (the chains' table)."""


def _grasp(p: Page, g: Key) -> dict[str, Any]:
    """A grasp's row, and its part below the table: image, chains, torques, warnings."""
    obj = p.get(*g, "object")
    failed = isinstance(p.get(*g, "error"), str)
    has_image = isinstance(obj, str) and p.get("images", "grasps", obj) is not MISSING
    return {
        **p.values(g, _ROW_FIELDS),
        "error": p.v(*g, "error") if failed else None,
        "failure": None if p.get(*g, "failure") is None else p.v(*g, "failure"),
        "dropped": p.get(*g, "passed") is False,
        "why": p.cell(*g, "failure"),
        "image": p.named_figure("images", "grasps", obj) if has_image else None,
        "chains": [
            (p.name(*g, FORCES, c), p.v(*g, CONTACTS, c), p.v(*g, FORCES, c))
            for c, _ in p.items(*g, FORCES)
        ],
        "torques": p.entries(*g, "min_torque_nm"),
        "warnings": p.entries(*g, "warnings"),
    }


def grasps_context(p: Page) -> dict[str, Any]:
    """The context of the "Grasps" section."""
    if (stage := p.list_stage("grasps")) is not None:
        return {"stage": stage}
    return {"stage": None, "grasps": [_grasp(p, ("grasps", i)) for i in range(p.length("grasps"))]}
