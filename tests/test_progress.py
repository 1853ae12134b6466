"""The progress bar: drawn on a terminal only."""

import io

from mjhand.progress import Progress


def test_the_progress_bar_draws_on_a_terminal_only():
    class Tty(io.StringIO):
        def isatty(self):
            return True

    for stream, drawn in ((Tty(), True), (io.StringIO(), False)):
        with Progress("search", 4, stream) as bar:
            for _ in range(4):
                bar.advance()
        text = stream.getvalue()
        assert ("4/4" in text and "ETA" in text) == drawn
