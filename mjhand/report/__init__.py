"""The design report: one self-contained HTML page of everything ``mjhand design`` found.

Why: the stages print their tables and write their renders in many places; a designer deciding
on a hand wants one page that sets the figures beside the paper's targets and says what passed.
The page is plain HTML with inline CSS (no JavaScript, no network), so it opens offline in any
browser and the folder can be archived or mailed as it is. It is built from the summary alone.

- :mod:`~mjhand.report.publish`: :func:`write_report`, ``summary.json`` and the folder, atomically;
- :mod:`~mjhand.report.folder`: the folder's file names, the images copied in, the swap;
- :mod:`~mjhand.report.document`: the page, its sections in order (:data:`SECTIONS`);
- one module per section of the page, which reads the section's figures from the summary
  into the context of its template (``report/<section>.html`` of :mod:`mjhand.templating`,
  which holds the page's markup and words): :mod:`~mjhand.report.overview` ("Summary"),
  :mod:`~mjhand.report.hand`, :mod:`~mjhand.report.placement`, :mod:`~mjhand.report.kapandji`,
  :mod:`~mjhand.report.opposability`, :mod:`~mjhand.report.search`,
  :mod:`~mjhand.report.axes`, :mod:`~mjhand.report.gestures`, :mod:`~mjhand.report.grasps`;
- :mod:`~mjhand.report.page`: reading the summary and marking up its values;
- :mod:`~mjhand.report.markup`: the formatter :func:`fmt` and HTML escaping.
"""

from mjhand.report.document import SECTIONS
from mjhand.report.folder import IMAGES_DIR, INDEX_FILE, REPORT_DIR, SUMMARY_FILE
from mjhand.report.hand import LENGTH_TOLERANCE
from mjhand.report.markup import fmt
from mjhand.report.placement import SAME_TOLERANCE
from mjhand.report.publish import write_report

__all__ = [
    "IMAGES_DIR",
    "INDEX_FILE",
    "LENGTH_TOLERANCE",
    "REPORT_DIR",
    "SAME_TOLERANCE",
    "SECTIONS",
    "SUMMARY_FILE",
    "fmt",
    "write_report",
]
