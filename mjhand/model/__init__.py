from mjhand.model.mjcf import *  # noqa: F403
