"""The README stays true: its Quickstart is what CI runs, its figures are measured ones."""

import re

from mjhand.build import summarize
from mjhand.units import mm_from_m

from conftest import REPO

README = (REPO / "README.md").read_text()


def _quickstart_commands() -> list[str]:
    section = README.split("## Quickstart", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```sh\n(.*?)\n```", section, flags=re.S)


def test_quickstart_has_two_commands_and_ci_runs_the_second_verbatim():
    commands = _quickstart_commands()
    assert len(commands) == 2 and all("\n" not in c for c in commands)
    assert "mjhand design" in commands[0] and "pytest" in commands[1]
    ci_lines = (REPO / ".ci" / "run").read_text().splitlines()
    assert commands[1] in ci_lines


def test_readme_figures_are_the_measured_ones(hand):
    summary = summarize(hand)
    assert f"| mass | {summary.mass_kg * 1000:.1f} g |" in README
    assert f"| {summary.length_mm:.1f} mm |" in README
    assert f"| {summary.breadth_mm:.1f} mm |" in README
    tops = ", ".join(f"{name} {mm_from_m(z):.1f}" for name, z in hand.geometry.flexed_tops.items())
    assert tops + " mm" in README
