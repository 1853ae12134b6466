"""Writing a design run's report: ``summary.json`` and the report folder, atomically.

:func:`write_report` writes, into ``out_dir``:

- ``summary.json``: the summary dict (its schema is in the docstring of :func:`write_report`);
- ``report/index.html`` and ``report/images/``, a copy of every image the summary names, linked
  relatively (:mod:`mjhand.report.folder`).

Atomic: ``summary.json`` is written through :func:`mjhand.io.atomic_path`; the report folder is
built in a temporary sibling folder and renamed into place at the end, so an interrupted run
leaves the previous report (or none), never half of one.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from pathlib import Path
from typing import Any

from mjhand.io import atomic_path, output_errors, umask
from mjhand.report.document import render_html
from mjhand.report.folder import (
    IMAGES_DIR,
    INDEX_FILE,
    REPORT_DIR,
    SUMMARY_FILE,
    copy_images,
    replace_dir,
)


def write_report(summary: dict, out_dir: str | Path) -> Path:
    """Write ``out_dir/summary.json`` and ``out_dir/report/``; return the path of index.html.

    The summary (JSON-serialisable; numpy scalars and arrays and paths are converted):

    - ``mjhand_version``, ``spec``: strings;
    - ``hand``: name, dofs, joints, actuators, mass_g, length_mm, breadth_mm,
      flexed_tip_z_mm (finger -> z);
    - ``paper``: length_mm, mass_g_max, dofs, toi, finger_bases (finger -> base_mm,
      orientation_deg), thumb_base (x_mm, y_mm, z_mm, theta_deg);
    - ``placement``: fingers (as the paper's finger_bases), thumb_base, source;
    - ``search``: ``None`` or candidates, statuses (status -> count), exact, tol_mm, eps_mm,
      rsd_threshold_percent, best (``None`` or x_mm, y_mm, z_mm, theta_deg, toi, rsd_percent,
      reached), top (rows like best, best first), seconds;
    - ``kapandji``: :meth:`mjhand.metrics.kapandji_results.KapandjiResult.as_dict`;
    - ``toi``: :meth:`mjhand.metrics.opposability.OpposabilityResult.as_dict`;
    - ``gestures``: a list of :meth:`mjhand.gestures.GestureCheck.as_dict`;
    - ``grasps``: a list of :meth:`mjhand.grasp.GraspResult.as_dict`;
    - ``checks``: check name -> passed;
    - ``images``: paths relative to ``out_dir``: cameras (camera -> path), kapandji_sheet,
      search (plot name -> path), gesture_gallery, grasps (object -> path);
    - ``seconds``: stage -> wall-clock time [s].

    A stage that did not run is ``None`` or absent; one that failed is ``{"error": message}``.
    An image path that names no file renders as a note.

    Args:
        summary: the figures of one design run, as above.
        out_dir: the run's output folder; image paths are relative to it.
    """
    out_dir = Path(out_dir)
    text = json.dumps(summary, indent=2, default=_json_default) + "\n"
    data = json.loads(text)
    final = out_dir / REPORT_DIR
    with output_errors(final):
        out_dir.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(dir=out_dir, prefix=f".{REPORT_DIR}."))
        try:
            images = copy_images(data, out_dir, staging / IMAGES_DIR)
            (staging / INDEX_FILE).write_text(render_html(data, images), encoding="utf-8")
            # mkdtemp makes the folder private; give it the permissions a plain mkdir would.
            os.chmod(staging, 0o777 & ~umask())
            with atomic_path(out_dir / SUMMARY_FILE) as tmp:
                tmp.write_text(text, encoding="utf-8")
            replace_dir(staging, final)
        finally:
            shutil.rmtree(staging, ignore_errors=True)
    return final / INDEX_FILE


def _json_default(value: Any) -> Any:
    if isinstance(value, Path):
        return str(value)
    if hasattr(value, "tolist"):  # numpy scalars and arrays
        return value.tolist()
    raise TypeError(f"summary value {value!r} of type {type(value).__name__}: not JSON")
