from mjhand.grasp.protocol import *  # noqa: F403
