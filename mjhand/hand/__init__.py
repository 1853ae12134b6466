from mjhand.hand.description import *  # noqa: F403
