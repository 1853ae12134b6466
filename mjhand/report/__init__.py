from mjhand.report.html import *  # noqa: F403
