"""`mjhand design` on the built-in child hand: wall time per stage and peak memory.

Run: python benchmarks/design.py [OUT_DIR] (default: a temporary folder). Every stage of the
design method, as `mjhand design` runs them (its workers on the machine's cores), timed
stage by stage; peak resident memory of this process and of its largest worker
(``ru_maxrss`` of the process and of its children). For the whole command under the
system's own meter: ``/usr/bin/time -v mjhand design --out DIR``.
"""

from __future__ import annotations

import resource
import sys
import tempfile
import time

import mjhand  # noqa: F401  (GL back end before mujoco)
from mjhand.design import DesignOptions, run_design


def main(out_dir: str | None = None) -> None:
    options = DesignOptions(log=lambda line: None)
    began = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        summary = run_design(out_dir or tmp, options=options)
    wall = time.perf_counter() - began
    for name, seconds in options.seconds.items():
        print(f"{name:13s} {seconds:7.1f} s")
    print(f"{'total':13s} {wall:7.1f} s")
    own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    workers = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    print(f"peak memory: {own:.0f} MB in the main process, {workers:.0f} MB in the largest worker")
    checks = summary.get("checks", {})
    failed = [k for k, v in checks.items() if not v] if isinstance(checks, dict) else checks
    print(f"checks failed: {failed or 'none'}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
