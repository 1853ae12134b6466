"""Progress: a bar on a terminal, a plain line about every 10 s elsewhere, an ETA from the
measured rate, and a last line that says how the stage ended."""

import io

from mjhand.progress import Progress, Ticker, clock


class Tty(io.StringIO):
    def isatty(self):
        return True


class FakeClock:
    def __init__(self):
        self.now = 1000.0

    def __call__(self):
        return self.now


def test_the_progress_bar_is_drawn_in_place_on_a_terminal():
    stream, time = Tty(), FakeClock()
    with Progress("search", 4, stream, clock=time) as bar:
        for _ in range(4):
            time.now += 1.0
            bar.advance()
    text = stream.getvalue()
    assert "\r" in text and "[###" in text and "ETA" in text
    assert text.endswith("4/4 done in 4 s\x1b[K\n")


def test_a_log_gets_a_plain_line_about_every_10_s_with_an_eta_from_the_rate():
    stream, time = io.StringIO(), FakeClock()
    with Progress("kapandji", 100, stream, clock=time) as bar:
        for _ in range(100):
            time.now += 1.0  # one unit a second: 100 s in all
            bar.advance()
    lines = stream.getvalue().splitlines()
    assert "\r" not in stream.getvalue()
    assert len(lines) == 11  # at 10, 20, ... 100 s, and the last line
    assert lines[0] == "kapandji 10/100 (10 %) 10 s elapsed, ETA 01:30"
    assert lines[4] == "kapandji 50/100 (50 %) 50 s elapsed, ETA 00:50"
    assert lines[-1] == "kapandji 100/100 (100 %) done in 100 s"


def test_a_stage_stopped_early_ends_with_its_reason_not_an_eta():
    stream, time = io.StringIO(), FakeClock()
    with Progress("kapandji", 22908, stream, clock=time) as bar:
        for _ in range(267):
            time.now += 3.0
            bar.advance()
        bar.stop("the budget of 60 Kapandji tests is spent")
    last = stream.getvalue().splitlines()[-1]
    assert last == (
        "kapandji 267/22908 (1 %) stopped after 801 s: the budget of 60 Kapandji tests is spent"
    )
    assert "ETA" not in last


def test_the_ticker_reports_a_stage_without_a_count_every_10_s():
    stream, time = io.StringIO(), FakeClock()
    with Ticker("model", stream, clock=time, thread=False) as ticker:
        for _ in range(25):
            time.now += 1.0
            ticker.tick()
    assert stream.getvalue().splitlines() == ["  model: 10 s elapsed", "  model: 20 s elapsed"]


def test_long_etas_read_in_hours():
    assert clock(5984) == "1:39:44"
    assert clock(1566) == "26:06"
    assert clock(float("nan")) == "--:--"
