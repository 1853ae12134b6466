from mjhand.search.grid import *  # noqa: F403
