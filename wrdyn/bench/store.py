"""The benchmark's resumable store: one SQLite file, one row per finished case.

Why SQLite (and not Parquet parts): it is in the standard library (no extra dependency on a
cluster's client), every case is committed as its own transaction the moment it finishes (a
killed run loses nothing that had finished, and a half-written case cannot exist), the primary
key (job, key) makes duplicates impossible on resume, and the file can be read with any SQLite
tool. Only the client process writes; workers return their results to it.

Rows: ``job`` (what produced it: "switch", "paper", "calibration"), ``key`` (the case),
``status`` ("ok" or "error"), ``error`` (the exception and its traceback), ``value`` (the
result, pickled), ``seconds`` (the task's wall time on its worker), ``worker``, ``finished``
(Unix time). Values are pickled: the store is a local working file of one user's runs, not a
format for exchange (summary.json is that).
"""
import pickle
import sqlite3
import time
from pathlib import Path

from ..errors import WrdynError

SCHEMA = """
CREATE TABLE IF NOT EXISTS results (
    job TEXT NOT NULL, key TEXT NOT NULL, status TEXT NOT NULL, error TEXT,
    value BLOB, seconds REAL, worker TEXT, finished REAL,
    PRIMARY KEY (job, key));
"""


class Store:
    """A store file (created if absent). ``done(job)`` the finished keys, ``put`` one case,
    ``results(job)`` {key: value} of the cases that finished without error, ``errors(job)``
    {key: message}."""

    def __init__(self, path):
        self.path = Path(path)
        if str(path) != ":memory:":
            self.path.parent.mkdir(parents=True, exist_ok=True)
        try:
            self._db = sqlite3.connect(self.path, timeout=30.0)
            self._db.executescript(SCHEMA)
            self._db.execute("PRAGMA journal_mode=WAL")
        except sqlite3.DatabaseError as e:
            raise WrdynError(f"store {str(self.path)!r} is not a wrdyn store: {e}") from None

    def close(self):
        self._db.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def done(self, job):
        """Keys of the finished cases of ``job``, those that failed included."""
        return {k for (k,) in self._db.execute("SELECT key FROM results WHERE job = ?", (job,))}

    def put(self, job, key, value=None, status="ok", error=None, seconds=0.0, worker=""):
        """Record one finished case (one transaction); a key already there is replaced."""
        blob = None if value is None else pickle.dumps(value, protocol=5)
        with self._db:
            self._db.execute("INSERT OR REPLACE INTO results VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                             (job, key, status, error, blob, float(seconds), str(worker),
                              time.time()))

    def results(self, job):
        rows = self._db.execute("SELECT key, value FROM results WHERE job = ? AND status = 'ok'",
                                (job,))
        return {k: (None if v is None else pickle.loads(v)) for k, v in rows}

    def errors(self, job):
        return dict(self._db.execute(
            "SELECT key, error FROM results WHERE job = ? AND status = 'error'", (job,)))

    def count(self, job):
        return self._db.execute("SELECT COUNT(*) FROM results WHERE job = ?", (job,)).fetchone()[0]

    def seconds(self, job):
        """{key: task wall time [s]} of the finished cases."""
        return dict(self._db.execute("SELECT key, seconds FROM results WHERE job = ?", (job,)))

    def clear(self, job):
        with self._db:
            self._db.execute("DELETE FROM results WHERE job = ?", (job,))

    def forget_errors(self, job):
        with self._db:
            self._db.execute("DELETE FROM results WHERE job = ? AND status = 'error'", (job,))
