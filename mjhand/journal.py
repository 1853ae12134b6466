"""The search's journal: each verified candidate persisted the moment it is known.

An SQLite file in the output folder (write-ahead log, one transaction per result, synced),
so a search killed at any moment, even by SIGKILL, keeps every result written before the
kill and nothing half-written; running the same search again reads them back instead of
computing them. A candidate being computed at the moment of the kill is computed again: its
result was never written. The journal records what the search is (spec, space, settings);
another search into the same folder is refused, never mixed in.
"""

from __future__ import annotations

import json
import sqlite3
from pathlib import Path

from mjhand.errors import MjhandError

FILE = "journal.sqlite"


class JournalError(MjhandError):
    """An output folder holds the journal of another search."""


class Journal:
    def __init__(self, path: str | Path, identity: dict):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._db = sqlite3.connect(self.path, isolation_level=None)
        self._db.execute("PRAGMA journal_mode=WAL")
        self._db.execute("PRAGMA synchronous=FULL")
        with self._db:
            self._db.execute("CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT)")
            self._db.execute(
                "CREATE TABLE IF NOT EXISTS results (k INTEGER PRIMARY KEY, value TEXT NOT NULL)"
            )
            # One row per computation written: a candidate computed twice would show here.
            self._db.execute(
                "CREATE TABLE IF NOT EXISTS computed "
                "(n INTEGER PRIMARY KEY AUTOINCREMENT, k INTEGER)"
            )
        wanted = json.dumps(identity, sort_keys=True)
        row = self._db.execute("SELECT value FROM meta WHERE key = 'identity'").fetchone()
        if row is None:
            with self._db:
                self._db.execute("INSERT INTO meta VALUES ('identity', ?)", (wanted,))
        elif row[0] != wanted:
            stored = json.loads(row[0])
            differs = sorted(
                k for k in set(stored) | set(identity) if stored.get(k) != identity.get(k)
            )
            self.close()
            raise JournalError(
                f"{self.path.parent}: holds a search with another {', '.join(differs)}; "
                f"accepted: the same search to resume it, or another --out (or delete {self.path})"
            )
        self.results = {
            k: json.loads(v) for k, v in self._db.execute("SELECT k, value FROM results")
        }

    def put(self, k: int, value: dict) -> None:
        with self._db:
            self._db.execute("INSERT INTO results VALUES (?, ?)", (k, json.dumps(value)))
            self._db.execute("INSERT INTO computed (k) VALUES (?)", (k,))
        self.results[k] = value

    def computed(self) -> int:
        """Computations written so far, over every run into this folder."""
        return self._db.execute("SELECT COUNT(*) FROM computed").fetchone()[0]

    def close(self) -> None:
        self._db.close()
