"""The section "Grasps": a row per scenario, then each one's image, forces per chain, minimal
torques and MuJoCo warnings."""

from __future__ import annotations

from mjhand.report.markup import note, table
from mjhand.report.page import MISSING, Column, Key, Page


def _grasp_failure(p: Page, g: Key) -> str:
    if isinstance(p.get(*g, "error"), str):
        return f'<span class="fail">failed: {p.v(*g, "error")}</span>'
    if p.get(*g, "failure") is None:
        return "none"
    return p.v(*g, "failure")


_GRASP_COLUMNS: tuple[Column, ...] = (
    ("object", "object"),
    ("design goal", "design_goal"),
    ("passed", "passed"),
    ("held", "held"),
    ("max slip [mm]", "max_slip_mm"),
    ("max turn [deg]", "max_slip_deg"),
    ("final slip [mm]", "final_slip_mm"),
    ("contacts", "contacts"),
    ("normal force [N]", "normal_force_n"),
    ("epsilon, sum norm", "quality.epsilon_l1"),
    ("epsilon, max norm", "quality.epsilon_linf"),
    ("wrench space volume", "quality.volume"),
    ("min force scale", "min_force_scale"),
    ("failure", _grasp_failure),
)
"""The grasps' table: (header, the entry of a grasp it shows)."""


def grasps_section(p: Page) -> str:
    """The "Grasps" section."""
    if (stage_note := p.list_stage("grasps", "the grasp checks")) is not None:
        return stage_note
    out = [
        p.record_table(("grasps",), _GRASP_COLUMNS),
        "<p>Design goal: a grasp the hand is designed for; the grasps check passes when every "
        "design goal passes, and the other scenarios, the repertoire, are reported held or not. "
        "Slip: the object's motion in the palm frame from the moment the hand carries it; "
        "contacts and force at the end of the hold. Passed: held (lift, hold and shake) by the "
        "chains the scenario names. Epsilon (Ferrari-Canny, the normal forces bounded in sum "
        "or each; the max norm is not computed beyond three contacts) and the wrench space "
        "volume, of the hand's contacts at the start of the lift, per newton of normal force: "
        "zero without force closure. Min force scale: the smallest common scale "
        "on the actuators' force limits at which the grasp still holds (n/a: not measured, or "
        "the grasp fails at full force).</p>",
    ]
    for i in range(p.length("grasps")):
        g = ("grasps", i)
        obj = p.get(*g, "object")
        out.append(f'<h3 id="grasp-{i}">{p.v(*g, "object")}</h3>')
        if isinstance(p.get(*g, "error"), str):
            out.append(note("failed", f"Failed: {p.v(*g, 'error')}"))
            continue
        if p.get(*g, "passed") is False:
            out.append(note("failed", f"Grasp failed: {p.cell(*g, 'failure')}"))
        parts = []
        if isinstance(obj, str) and p.get("images", "grasps", obj) is not MISSING:
            parts.append(p.figure(p.name("images", "grasps", obj), "images", "grasps", obj))
        forces = p.items(*g, "per_chain_force_n")
        if forces:
            parts.append(
                table(
                    ["chain", "contacts", "normal force [N]"],
                    [
                        [
                            p.name(*g, "per_chain_force_n", c),
                            p.v(*g, "per_chain_contacts", c),
                            p.v(*g, "per_chain_force_n", c),
                        ]
                        for c, _ in forces
                    ],
                )
            )
        torques = p.entries(*g, "min_torque_nm")
        if torques:
            parts.append(table(["actuator", "minimal torque [N m]"], torques))
        else:
            parts.append(
                note(
                    "notrun",
                    "Minimal torques not available: not measured, or the grasp fails at the "
                    "full force limits.",
                )
            )
        warnings = p.entries(*g, "warnings")
        if warnings:
            parts.append(table(["MuJoCo warning", "count"], warnings))
        out.append(f'<div class="grasp">{"".join(parts)}</div>')
    return "\n".join(out)
