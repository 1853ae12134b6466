"""`mjhand design` on hands of several sizes: wall time per stage, peak memory, the checks.

Run: python benchmarks/design.py [LENGTHxBREADTH ...] (default: 190x85). Every stage of the
design method, as `mjhand design` runs them (its workers on the machine's cores), timed
stage by stage, first on the built-in child hand (the baseline, in this process), then on
each size given (fingers placed by mjhand.placement); the ratio of each total to the
baseline's. Peak resident memory of this process and of its largest worker (``ru_maxrss``).
For the whole command under the system's own meter: ``/usr/bin/time -v mjhand design``.
"""

from __future__ import annotations

import resource
import sys
import tempfile
import time

import mjhand  # noqa: F401  (GL back end before mujoco)
from mjhand.design import DesignOptions, run_design


def _run(size: tuple[float, float] | None) -> float:
    options = DesignOptions(log=lambda line: None)
    name = "child hand (built-in)" if size is None else f"{size[0]:g} x {size[1]:g} mm"
    began = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        if size is None:
            summary = run_design(tmp, options=options)
        else:
            summary = run_design(tmp, length_mm=size[0], breadth_mm=size[1], options=options)
    wall = time.perf_counter() - began
    print(f"[{name}]")
    for stage, seconds in options.seconds.items():
        beside = options.beside.get(stage)
        note = f" (beside {', '.join(beside)})" if beside else ""
        print(f"  {stage:13s} {seconds:7.1f} s{note}")
    print(f"  {'total':13s} {wall:7.1f} s")
    checks = summary.get("checks", {})
    failed = [k for k, v in checks.items() if not v] if isinstance(checks, dict) else checks
    print(f"  checks failed: {failed or 'none'}")
    return wall


def main(sizes: list[str]) -> None:
    baseline = _run(None)
    for text in sizes or ["190x85"]:
        length, breadth = (float(v) for v in text.lower().split("x"))
        wall = _run((length, breadth))
        print(f"  {wall / baseline:.2f}x the child hand's {baseline:.1f} s")
    own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    workers = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    print(f"peak memory: {own:.0f} MB in the main process, {workers:.0f} MB in the largest worker")


if __name__ == "__main__":
    main(sys.argv[1:])
