from mjhand.cli.main import *  # noqa: F403
