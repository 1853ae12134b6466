"""The report folder: its file names, the images copied into it, and its atomic swap.

``out_dir/summary.json`` beside ``out_dir/report/``, which holds ``index.html`` and
``images/``, a copy of every image the summary names, linked relatively.
"""

from __future__ import annotations

import os
import re
import shutil
import tempfile
from pathlib import Path
from typing import Any

from mjhand.report.page import Key

SUMMARY_FILE = "summary.json"
REPORT_DIR = "report"
INDEX_FILE = "index.html"
IMAGES_DIR = "images"


def replace_dir(new: Path, final: Path) -> None:
    """Rename the folder ``new`` onto ``final``, replacing an old one only at the end."""
    if not final.exists() and not final.is_symlink():
        os.replace(new, final)
        return
    old = Path(tempfile.mkdtemp(dir=final.parent, prefix=f".{final.name}.old."))
    old.rmdir()
    os.replace(final, old)
    try:
        os.replace(new, final)
    except BaseException:
        os.replace(old, final)
        raise
    if old.is_dir() and not old.is_symlink():
        shutil.rmtree(old, ignore_errors=True)
    else:
        old.unlink(missing_ok=True)


def _image_paths(node: Any, key: Key) -> list[tuple[Key, str]]:
    """(summary key, path) of every string under ``images``."""
    if isinstance(node, str):
        return [(key, node)]
    if isinstance(node, dict):
        return [kp for k, v in node.items() for kp in _image_paths(v, (*key, k))]
    if isinstance(node, list):
        return [kp for i, v in enumerate(node) for kp in _image_paths(v, (*key, i))]
    return []


def copy_images(data: dict, out_dir: Path, images_dir: Path) -> dict[Key, str]:
    """Copy each image that exists into ``images_dir``; summary key -> src relative to the page."""
    images_dir.mkdir()
    sources: dict[Key, str] = {}
    taken: set[str] = set()
    for key, path in _image_paths(data.get("images"), ("images",)):
        source = out_dir / path
        if not source.is_file():
            continue
        stem = "-".join(re.sub(r"[^A-Za-z0-9_.-]+", "_", str(k)) for k in key[1:]) or "image"
        name, n = f"{stem}{source.suffix.lower()}", 1
        while name in taken:
            n += 1
            name = f"{stem}-{n}{source.suffix.lower()}"
        taken.add(name)
        shutil.copyfile(source, images_dir / name)
        sources[key] = f"{IMAGES_DIR}/{name}"
    return sources
