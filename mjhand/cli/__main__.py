"""``python -m mjhand.cli``: the same as the ``mjhand`` command."""

from mjhand.cli import main

raise SystemExit(main())
