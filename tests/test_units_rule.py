"""``mjhand/units.py`` is the only conversion between the spec's units (mm, deg, g) and the
model's (m, rad, kg). Ruff bans numpy's and math's angle conversions (TID251, pyproject.toml);
this test catches what ruff cannot: a length or a mass scaled by hand, ``x * 1e-3`` or
``mass / 1000``."""

import ast
import tomllib

from tests.conftest import REPO

SCALES = (1e-3, 1e3)
"""The factors of a millimetre or a gram conversion (0.001 and 1000 are the same numbers)."""

NOT_UNITS = {
    # imageio's frame duration is in milliseconds: a time, not one of the spec's units.
    ("mjhand/render.py", "1000 / fps"),
}
"""(module, expression) pairs that scale by 1000 and are allowed, each with its reason."""


def _scale(node: ast.expr) -> bool:
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub | ast.UAdd):
        node = node.operand
    return (
        isinstance(node, ast.Constant)
        and isinstance(node.value, int | float)
        and not isinstance(node.value, bool)
        and any(node.value == s for s in SCALES)
    )


def scaled_by_hand(rel: str, text: str) -> list[str]:
    """The multiplications and divisions by 1e-3 or 1000 in one module's ``text``, as
    ``path:line: expression``, less those of :data:`NOT_UNITS`."""
    found = []
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Mult | ast.Div):
            operands = (node.left, node.right)
        elif isinstance(node, ast.AugAssign) and isinstance(node.op, ast.Mult | ast.Div):
            operands = (node.value,)
        else:
            continue
        if any(_scale(o) for o in operands):
            segment = ast.get_source_segment(text, node)
            if (rel, segment) not in NOT_UNITS:
                found.append(f"{rel}:{node.lineno}: {segment}")
    return found


def test_no_module_but_units_scales_by_1000():
    """Mutation checked: ``tol=tol_mm * 1e-3`` put back in mjhand/metrics/kapandji.py (for
    ``m_from_mm(tol_mm)``) fails here, and so does ``mass_kg * 1000`` in mjhand/build.py."""
    found = []
    for path in sorted((REPO / "mjhand").rglob("*.py")):
        rel = path.relative_to(REPO).as_posix()
        if rel != "mjhand/units.py":
            found += scaled_by_hand(rel, path.read_text(encoding="utf-8"))
    assert not found, "convert with mjhand.units (m_from_mm, mm_from_m, ...):\n" + "\n".join(found)


def test_the_scan_sees_every_form():
    """The scan's own cases: either side, a division, an augmented assignment, a negative
    factor; another factor, a comparison and units.py's own text pass."""
    bad = "a = x * 1e-3\nb = 1000 * x\nc = x / 1e3\nx *= 0.001\nd = x * -1000.0\n"
    assert len(scaled_by_hand("m.py", bad)) == 5
    fine = "a = x * 1e-6\nb = x < 1e-3\nc = x // 1000\nd = 2 * x\n"
    assert scaled_by_hand("m.py", fine) == []
    assert scaled_by_hand("mjhand/render.py", "d = 1000 / fps\n") == []


def test_ruff_bans_the_angle_conversions_outside_units():
    """The banned-API rule is on and names numpy's and math's angle conversions; only
    units.py (and the tests, which check it with numpy's own) may call them."""
    lint = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["ruff"]["lint"]
    assert "TID251" in lint["select"]
    banned = set(lint["flake8-tidy-imports"]["banned-api"])
    assert banned == {
        "numpy.radians",
        "numpy.degrees",
        "numpy.deg2rad",
        "numpy.rad2deg",
        "math.radians",
        "math.degrees",
    }
    ignored = {path for path, rules in lint["per-file-ignores"].items() if "TID251" in rules}
    assert ignored == {
        "mjhand/units.py",
        "tests/**",
        "benchmarks/**",
    }
