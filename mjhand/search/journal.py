"""The search's journal: each verified candidate persisted the moment it is known.

An SQLite file in the output folder (write-ahead log, one transaction per result, synced),
so a search killed at any moment, even by SIGKILL, keeps every result written before the
kill and nothing half-written; running the same search again reads them back instead of
computing them. A candidate being computed at the moment of the kill is computed again: its
result was never written. The journal records what the search is (spec, space, settings);
another search into the same folder is refused, never mixed in. A file that is not such a
journal (a truncated copy, a disk error, another program's database) is refused and left as
it is, never overwritten.
"""

from __future__ import annotations

import contextlib
import json
import sqlite3
from pathlib import Path

from mjhand.errors import JournalError, OutputError
from mjhand.io import output_errors

FILE = "journal.sqlite"


TABLES = {"meta", "results", "computed", "sqlite_sequence"}


class Journal:
    def __init__(self, path: str | Path, identity: dict):
        self.path = Path(path)
        with output_errors(self.path):
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._db = sqlite3.connect(self.path, isolation_level=None)
        try:
            self._open(identity)
        except BaseException as exc:
            self._db.close()
            if isinstance(exc, sqlite3.OperationalError):
                raise OutputError(f"{self.path}: cannot write: {exc}", str(exc)) from None
            if isinstance(exc, sqlite3.DatabaseError):
                raise self._broken(str(exc)) from None
            if isinstance(exc, ValueError):  # a row that is not JSON
                raise self._broken("a result that is not JSON") from None
            raise

    def _broken(self, reason: str) -> JournalError:
        return JournalError(
            f"{self.path}: not a journal mjhand can resume ({reason}); it is left as it is; "
            f"accepted: another --out, or --fresh to move {self.path.parent} aside"
        )

    def _open(self, identity: dict) -> None:
        # Read before anything is written: a foreign or broken file is never touched.
        tables = {
            r[0] for r in self._db.execute("SELECT name FROM sqlite_master WHERE type = 'table'")
        }
        wanted = json.dumps(identity, sort_keys=True)
        if tables and not ({"meta", "results", "computed"} <= tables <= TABLES):
            raise self._broken(f"an SQLite database with tables {', '.join(sorted(tables))}")
        self._db.execute("PRAGMA journal_mode=WAL")
        self._db.execute("PRAGMA synchronous=FULL")
        if not tables:
            with self._transaction():
                self._db.execute("CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT)")
                self._db.execute(
                    "CREATE TABLE results (k INTEGER PRIMARY KEY, value TEXT NOT NULL)"
                )
                # One row per computation written: a candidate computed twice would show here.
                self._db.execute(
                    "CREATE TABLE computed (n INTEGER PRIMARY KEY AUTOINCREMENT, k INTEGER)"
                )
                self._db.execute("INSERT INTO meta VALUES ('identity', ?)", (wanted,))
        row = self._db.execute("SELECT value FROM meta WHERE key = 'identity'").fetchone()
        if row is None:
            raise self._broken("no identity: not written by a search")
        if row[0] != wanted:
            stored = json.loads(row[0])
            if not isinstance(stored, dict):
                raise self._broken("an identity that is not a table")
            differs = sorted(
                k for k in set(stored) | set(identity) if stored.get(k) != identity.get(k)
            )
            raise JournalError(
                f"{self.path.parent}: holds a search with another {', '.join(differs)}; "
                f"accepted: the same search to resume it, or another --out (or --fresh to "
                f"move it aside)"
            )
        self.results = {
            k: json.loads(v) for k, v in self._db.execute("SELECT k, value FROM results")
        }

    @contextlib.contextmanager
    def _transaction(self):
        """All or nothing, even when a signal interrupts it between two statements."""
        self._db.execute("BEGIN IMMEDIATE")
        try:
            yield
        except BaseException:
            self._db.execute("ROLLBACK")
            raise
        self._db.execute("COMMIT")

    def put(self, k: int, value: dict) -> None:
        with output_errors(self.path), self._transaction():
            self._db.execute("INSERT INTO results VALUES (?, ?)", (k, json.dumps(value)))
            self._db.execute("INSERT INTO computed (k) VALUES (?)", (k,))
        self.results[k] = value

    def computed(self) -> int:
        """Computations written so far, over every run into this folder."""
        return self._db.execute("SELECT COUNT(*) FROM computed").fetchone()[0]

    def close(self) -> None:
        self._db.close()
