"""Sphinx configuration for the mjhand API reference.

Every module of the package is documented with autodoc on one page (``index.rst`` uses the
``mjhand-modules`` directive below, which walks the package), so the docstrings'
cross-references (``:func:``, ``:class:``, ...) resolve against each other. ``nitpicky``
with ``-W`` in ``.ci/run`` makes a reference that does not resolve fail the build.

Names are written as the code imports them (``mjhand.spec.HandSpec``, or ``Scenario`` where
the module imports it); ``_resolve_imported`` maps them to the module that defines them.

Build: ``python -m sphinx -b html -n -W --keep-going docs/api <outdir>`` (see
docs/development.md).
"""

from __future__ import annotations

import importlib
import pkgutil

from docutils import nodes
from docutils.statemachine import StringList
from sphinx.addnodes import pending_xref
from sphinx.util.docutils import SphinxDirective
from sphinx.util.nodes import nested_parse_with_titles

import mjhand

project = "mjhand"
extensions = ["sphinx.ext.autodoc"]
autodoc_member_order = "bysource"
autodoc_typehints = "none"  # signatures stay as written; annotations are not references
nitpicky = True

# No network in CI, so intersphinx cannot fetch the inventories of Python, NumPy, MuJoCo
# and the rest: their names cannot resolve and are ignored by pattern here (the standard
# library modules and the third-party packages the docstrings name). Nothing of mjhand is
# ignored: a reference to an mjhand name that does not exist fails the build.
nitpick_ignore_regex = [
    (r"py:.*", r"(np|numpy|mujoco|dm_control|mink|scipy|markupsafe)(\..*)?"),
    (r"py:.*", r"(time|dataclasses|html|pathlib|typing|collections|os|json)\..*"),
]
# The docstrings are written to be read as plain text first: their indented continuation
# lines and ``|---|`` tables are not always valid reST. Those layout messages are not
# reference errors, so they do not fail the build (-W); every ref.* warning still does.
suppress_warnings = ["docutils"]


def module_names() -> list[str]:
    names = [mjhand.__name__]
    for info in pkgutil.walk_packages(mjhand.__path__, prefix=mjhand.__name__ + "."):
        if info.name.split(".")[-1] != "__main__":
            names.append(info.name)
    return sorted(names)


class ModulesDirective(SphinxDirective):
    """One section with ``automodule`` per module of the package."""

    def run(self) -> list[nodes.Node]:
        lines: list[str] = []
        for name in module_names():
            # Members defined in the module only (not its __all__ re-exports), each once.
            lines += [
                name,
                "=" * len(name),
                "",
                f".. automodule:: {name}",
                "   :members:",
                "   :undoc-members:",
                "   :ignore-module-all:",
                "",
            ]
        node = nodes.section()
        node.document = self.state.document
        nested_parse_with_titles(self.state, StringList(lines, source="mjhand-modules"), node)
        return node.children


def _lookup(path: str) -> object | None:
    """The object at a dotted ``path`` (a module, then attributes), or None."""
    parts = path.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj: object = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        try:
            for part in parts[i:]:
                obj = getattr(obj, part)
        except AttributeError:
            return None
        return obj
    return None


def _canonical(target: str, module: str | None) -> str | None:
    """Where ``target`` is documented, if it is a name imported from where it is defined.

    The docstrings name objects as they are imported: ``mjhand.spec.HandSpec`` (re-exported
    by the package), or ``Scenario`` in a module that imports it. autodoc documents each
    object once, in the module that defines it (``mjhand.spec.types.HandSpec``); this maps
    the first name to the second. A name that is not found stays unresolved (an error).
    """
    scopes = [target] + ([f"{module}.{target}"] if module else [])
    for path in scopes:
        parts = path.split(".")
        # The longest prefix that is a class or function, then the rest (its attributes).
        for i in range(len(parts), 0, -1):
            obj = _lookup(".".join(parts[:i]))
            qualname = getattr(obj, "__qualname__", None)
            owner = getattr(obj, "__module__", None)
            if obj is not None and isinstance(qualname, str) and isinstance(owner, str):
                rest = parts[i:]
                is_field = len(rest) == 1 and rest[0] in getattr(obj, "__dataclass_fields__", {})
                if rest and _lookup(path) is None and not is_field:
                    break  # no such attribute (a dataclass field has none on its class)
                return ".".join([owner, qualname, *rest])
    return None


def _resolve_imported(app, env, node: pending_xref, contnode: nodes.Element):
    """``missing-reference``: a name as imported, resolved to where it is documented."""
    if node.get("refdomain") != "py" or not node["reftarget"].split(".")[0]:
        return None  # another domain, or a relative ``.name`` Sphinx has already tried
    target = node["reftarget"]
    module = node.get("py:module")
    domain = env.get_domain("py")
    canonical = _canonical(target, module)
    if canonical is None:
        # A constant has no __module__: the documented constant of that name that is it.
        value = _lookup(target)
        if value is None and module:
            value = _lookup(f"{module}.{target}")
        last = target.rsplit(".", 1)[-1]
        same = [
            name
            for name, entry in domain.objects.items()
            if entry.objtype == "data" and name.endswith(f".{last}") and _lookup(name) is value
        ]
        canonical = same[0] if value is not None and len(same) == 1 else None
    if canonical is None or canonical == target or not canonical.startswith("mjhand."):
        return None
    node = node.deepcopy()
    node["reftarget"] = canonical
    node["refspecific"] = False
    return domain.resolve_xref(
        env, node["refdoc"], app.builder, node["reftype"], canonical, node, contnode
    )


def setup(app):
    app.add_directive("mjhand-modules", ModulesDirective)
    app.connect("missing-reference", _resolve_imported)
