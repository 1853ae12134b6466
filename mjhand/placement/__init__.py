from mjhand.placement.layout import *  # noqa: F403
