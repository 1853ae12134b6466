from mjhand.gestures.library import *  # noqa: F403
