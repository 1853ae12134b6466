"""The thumb-base search: which base gives the hand the most opposable thumb.

A space of candidate bases (:mod:`~mjhand.search.space`, TOML) is cut down by a reach screen
(:mod:`~mjhand.search.screen`); the Thumb Opposability Index of each base left is measured
and the Kapandji test verifies them (:mod:`~mjhand.search.task`, on worker processes) in the
grid search (:mod:`~mjhand.search.grid`), whose verifications a resumable SQLite journal
keeps (:mod:`~mjhand.search.journal`). :mod:`mjhand.search.optimiser` searches the same
space by differential evolution (imported from there: it loads ``scipy.optimize``). Both
return a :class:`SearchResult` (:mod:`~mjhand.search.results`), written as CSV, JSON and
maps (:mod:`~mjhand.search.write`, :mod:`~mjhand.search.plots`).
"""

from mjhand.search.grid import run_search
from mjhand.search.results import STATUSES, Row, SearchResult
from mjhand.search.screen import ReachScreen
from mjhand.search.space import (
    Interval,
    SearchSpace,
    SpaceError,
    default_space,
    load_space,
    parse_space,
)
from mjhand.search.task import VerifyTask, verify_task
from mjhand.search.write import top_table, write_search

__all__ = [
    "STATUSES",
    "Interval",
    "ReachScreen",
    "Row",
    "SearchResult",
    "SearchSpace",
    "SpaceError",
    "VerifyTask",
    "default_space",
    "load_space",
    "parse_space",
    "run_search",
    "top_table",
    "verify_task",
    "write_search",
]
