"""The package as installed: every module folder is listed for setuptools, and the shipped
data is found through :mod:`mjhand.data` alone."""

import tomllib
from pathlib import Path

from mjhand import data as shipped

REPO = Path(__file__).resolve().parents[1]


def test_every_package_folder_is_installed():
    """A subpackage left out of pyproject's list would import from a checkout and fail once
    installed. Mutation checked: dropping ``mjhand.data`` from the list fails here."""
    listed = set(
        tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"]
    )
    on_disk = {
        ".".join(p.parent.relative_to(REPO).parts) for p in (REPO / "mjhand").rglob("__init__.py")
    }
    assert on_disk <= listed, sorted(on_disk - listed)
    assert listed - on_disk == {"mjhand.data.gestures", "mjhand.data.gestures.sequences"}


def test_shipped_data_is_found_one_way():
    """Each kind lists its files and reads them; the gesture library is the repo's own."""
    assert shipped.names("specs") == ["child_hand"]
    assert shipped.names("hands") == ["adroit", "child_hand", "myohand"]
    assert {"can", "phone"} <= set(shipped.names("grasps"))
    assert "can" in shipped.names("objects")
    assert shipped.names("spaces") == ["default"]
    assert shipped.folder("gestures") == REPO / "gestures"
    assert "pointing" in shipped.names("gestures")
    assert shipped.read("specs", "child_hand").startswith("#")
    assert {"model_card.md", "report/page.html", "report/kapandji.html"} <= set(
        shipped.names("templates")
    )


def test_the_templates_ship_in_the_wheel():
    """Every template is package data, and jinja2 is a dependency: an installed mjhand writes
    its report and model card. Mutation checked: ``templates/*.j2`` in place of
    ``templates/**/*.j2`` in pyproject's package data fails here (the report's are in a
    folder)."""
    project = tomllib.loads((REPO / "pyproject.toml").read_text())
    patterns = project["tool"]["setuptools"]["package-data"]["mjhand.data"]
    here = REPO / "mjhand" / "data"
    packaged = {p for pattern in patterns for p in here.glob(pattern)}
    templates = set((here / "templates").rglob("*.j2"))
    assert templates and templates <= packaged, sorted(map(str, templates - packaged))
    assert any(d.startswith("jinja2") for d in project["project"]["dependencies"])


def test_public_api_resolves_and_import_stays_light():
    """Every name of ``mjhand.__all__`` imports; ``import mjhand`` alone loads neither
    mujoco nor numpy, so a refused run answers at once. Mutation checked: an eager
    ``from mjhand.model import build_model`` in ``mjhand/__init__.py`` fails the second part."""
    import subprocess
    import sys

    import mjhand

    for name in mjhand.__all__:
        assert getattr(mjhand, name) is not None, name
    loaded = subprocess.run(
        [
            sys.executable,
            "-c",
            "import sys, mjhand; print('mujoco' in sys.modules, 'numpy' in sys.modules)",
        ],
        capture_output=True,
        text=True,
        check=True,
        cwd=REPO,
    ).stdout.split()
    assert loaded == ["False", "False"]


def _modules():
    import ast

    for path in sorted((REPO / "mjhand").rglob("*.py")):
        yield path.relative_to(REPO), path.read_text(), ast.parse(path.read_text())


def test_the_layout_rules_hold():
    """Every module under 500 lines; no module imports another's private (``_``) name; no
    XML written beside dm_control's ``mjcf`` (no ``xml.*`` or ``lxml`` import).

    Mutations checked: ``from mjhand.model.mjcf import _PRECISION`` added to
    mjhand/build.py, and ``import xml.etree.ElementTree`` added to mjhand/model/mjcf.py,
    each fail here."""
    import ast

    long, private, xml = [], [], []
    for rel, text, tree in _modules():
        if text.count("\n") > 500:
            long.append(f"{rel}: {text.count(chr(10))} lines")
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("mjhand"):
                private += [
                    f"{rel}: {node.module}.{a.name}"
                    for a in node.names
                    if a.name.startswith("_") and not a.name.startswith("__")
                ]
            if isinstance(node, ast.Import | ast.ImportFrom):
                names = [node.module or ""] if isinstance(node, ast.ImportFrom) else []
                names += [a.name for a in node.names]
                xml += [f"{rel}: {n}" for n in names if n.startswith(("xml.", "lxml"))]
    assert not long, long
    assert not private, private
    assert not xml, xml


LONGEST_FUNCTION = 80
"""Lines (``def`` to its last line) a function or method of mjhand may take."""


def test_no_function_is_over_80_lines():
    """No function or method in mjhand/ is over :data:`LONGEST_FUNCTION` lines: a longer one
    is split into phases whose names say what each does.

    Mutation checked: 30 lines of ``pass`` added to mjhand/search/grid.py's ``run_search``
    (55 lines) fail here, naming it."""
    import ast

    def functions(node, prefix=""):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.ClassDef):
                yield from functions(child, f"{prefix}{child.name}.")
            elif isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef):
                yield f"{prefix}{child.name}", child.end_lineno - child.lineno + 1
                yield from functions(child, f"{prefix}{child.name}.")
            else:
                yield from functions(child, prefix)

    long = {
        f"{rel.as_posix()}: {name}": lines
        for rel, _, tree in _modules()
        for name, lines in functions(tree)
        if lines > LONGEST_FUNCTION
    }
    assert not long, long


def test_every_error_class_is_in_the_errors_module():
    """Every :class:`mjhand.errors.MjhandError` subclass is defined in mjhand/errors.py, or in
    its package's own ``errors.py`` (the grasp package's), so that the errors a user can meet
    are read in one place a package (docs/errors.md lists them).

    Mutation checked: ``class BusyError(MjhandError)`` put back in mjhand/lock.py fails here."""
    import ast

    errors = {
        node.name
        for node in ast.walk(ast.parse((REPO / "mjhand" / "errors.py").read_text()))
        if isinstance(node, ast.ClassDef)
    }
    elsewhere_allowed = {"mjhand/grasp/errors.py: PinchError", "mjhand/grasp/errors.py: GraspError"}
    elsewhere = []
    for rel, _, tree in _modules():
        if rel.as_posix() == "mjhand/errors.py":
            continue
        for node in ast.walk(tree):
            if isinstance(node, ast.ClassDef):
                bases = {getattr(b, "id", getattr(b, "attr", "")) for b in node.bases}
                if bases & errors:
                    elsewhere.append(f"{rel.as_posix()}: {node.name}")
    assert set(elsewhere) == elsewhere_allowed, sorted(elsewhere)


def test_the_test_folders_are_packages_mirroring_mjhand():
    """Each folder of tests/ is a package (its test files may then share basenames, e.g.
    tests/grasp/test_renders.py and tests/gestures/test_renders.py) and mirrors a package of
    mjhand/: tests/<path> for mjhand/<path>.

    Mutation checked: a folder tests/nowhere/ with an __init__.py fails the mirror; one
    without fails the first part."""
    folders = [p for p in (REPO / "tests").rglob("*") if p.is_dir() and p.name != "__pycache__"]
    assert [p for p in [REPO / "tests", *folders] if not (p / "__init__.py").is_file()] == []
    unmirrored = [
        p.relative_to(REPO).as_posix()
        for p in folders
        if not (REPO / "mjhand" / p.relative_to(REPO / "tests") / "__init__.py").is_file()
    ]
    assert unmirrored == []
