"""The results store of a campaign: an embedded SQLite database (stdlib ``sqlite3``).

One row per finished run in ``runs`` (unique key: campaign, problem, algorithm, seed, budget
hash), the campaign's configuration in ``campaigns`` and one row per invocation in
``sessions``. Every write is one short ``BEGIN IMMEDIATE ... COMMIT`` transaction, the database
is in WAL mode with a busy timeout, so several processes may write the same file at once and a
process killed at any instant leaves every committed run intact (``docs/campaigns.md``).

Floats are stored as SQLite REAL (IEEE doubles) and, inside the JSON columns, with Python's
shortest round-trip ``repr``: a value read back is bit-identical to the value written.
"""

from __future__ import annotations

import json
import math
import sqlite3
import time
from pathlib import Path

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import os
    from typing import Any

__all__ = ["ResultStore", "SCHEMA_VERSION", "RUN_COLUMNS", "StoreError"]

SCHEMA_VERSION = 1

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (
    key   TEXT PRIMARY KEY,
    value TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS campaigns (
    name       TEXT PRIMARY KEY,
    config     TEXT NOT NULL,          -- JSON: the whole campaign configuration
    created_at TEXT NOT NULL,
    updated_at TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS sessions (
    id          INTEGER PRIMARY KEY AUTOINCREMENT,
    campaign    TEXT NOT NULL,
    command     TEXT,                  -- the command line that ran the session
    machine     TEXT NOT NULL,         -- JSON: platform, CPU count, package versions
    executor    TEXT NOT NULL,         -- 'serial', 'processes:N' or 'dask:ADDRESS'
    started_at  TEXT NOT NULL,
    finished_at TEXT,
    n_planned   INTEGER,               -- runs of the campaign not yet done when it started
    n_written   INTEGER                -- runs it wrote (NULL while running or if killed)
);
CREATE TABLE IF NOT EXISTS runs (
    id           INTEGER PRIMARY KEY AUTOINCREMENT,
    campaign     TEXT NOT NULL,
    problem      TEXT NOT NULL,
    algorithm    TEXT NOT NULL,
    seed         INTEGER NOT NULL,
    budget_hash  TEXT NOT NULL,        -- hash of everything but the seed that defines the run
    config       TEXT NOT NULL,        -- JSON: problem, options, algorithm, options, budget
    pop_size     INTEGER,
    n_gen_max    INTEGER,
    n_evals_max  INTEGER,
    status       TEXT NOT NULL,        -- 'done' or 'failed'
    message      TEXT,                 -- traceback of a failed run
    best_f       REAL,                 -- objective of the best design (feasible if any)
    best_x       TEXT,                 -- JSON {variable: value}, in the problem's units
    best_errors  TEXT,                 -- JSON {error name: value}: every error term
    best_cv      REAL,                 -- constraint violation of the best design (0: feasible)
    feasible     INTEGER,
    n_evals      INTEGER,
    n_gen        INTEGER,
    setup_s      REAL,                 -- building the problem and algorithm
    wall_s       REAL,                 -- minimize(), wall clock
    cpu_s        REAL,                 -- minimize(), CPU time of the worker process
    history      TEXT,                 -- JSON {"n_gen": [...], "n_evals": [...], "best_f": [...]}
    worker       TEXT,                 -- host:pid that ran it
    versions     TEXT,                 -- JSON: package versions in the worker
    started_at   TEXT,
    finished_at  TEXT,
    written_at   TEXT NOT NULL,
    UNIQUE (campaign, problem, algorithm, seed, budget_hash)
);
CREATE INDEX IF NOT EXISTS runs_by_cell ON runs (campaign, problem, algorithm);
"""

#: columns of ``runs`` a record (dict) may carry; the JSON ones are encoded on write
RUN_COLUMNS = ("campaign", "problem", "algorithm", "seed", "budget_hash", "config", "pop_size",
               "n_gen_max", "n_evals_max", "status", "message", "best_f", "best_x", "best_errors",
               "best_cv", "feasible", "n_evals", "n_gen", "setup_s", "wall_s", "cpu_s", "history",
               "worker", "versions", "started_at", "finished_at")
_JSON_COLUMNS = ("config", "best_x", "best_errors", "history", "versions")
_KEY = ("campaign", "problem", "algorithm", "seed", "budget_hash")


class StoreError(ValueError):
    """A store file that cannot be used: a directory, not SQLite, another program's database,
    damaged (e.g. truncated) or holding hand-edited rows that do not decode. The message is one
    line naming the file and what is wrong."""


_SQLITE_MAGIC = b"SQLite format 3\x00"
_TABLES = {"meta", "campaigns", "sessions", "runs"}


def _guarded(fn):
    """Turn SQLite's and JSON's errors inside a store method into a :class:`StoreError`."""
    import functools

    @functools.wraps(fn)
    def wrapper(self, *args, **kwargs):
        try:
            return fn(self, *args, **kwargs)
        except StoreError:
            raise
        except sqlite3.DatabaseError as exc:  # also OperationalError (after the busy retries)
            raise StoreError(f"{self.path}: unreadable store ({exc}); the file is damaged or not a campaign "
                             f"store: restore it from a copy or use another --store") from None
    return wrapper


def _now():
    return time.strftime("%Y-%m-%dT%H:%M:%S%z")


def _dumps(value):
    # shortest round-trip floats; NaN/inf are not JSON: None stands for "no value"
    return json.dumps(_clean(value), separators=(",", ":"), allow_nan=False)


def _clean(v):
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {str(k): _clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_clean(x) for x in v]
    if hasattr(v, "item") and not isinstance(v, (str, bytes)):  # numpy scalars
        return _clean(v.item())
    return v


class ResultStore:
    """A campaign results database (SQLite file, created on first use).

    Parameters
    ----------
    path : str or Path
        The database file (conventionally ``*.db``). Use a local disk: SQLite's WAL mode needs
        shared memory, which network file systems do not provide.
    timeout : float, default 120
        Seconds a write waits for another process's transaction before failing.

    Notes
    -----
    The store is a context manager; :meth:`close` it (or leave the ``with`` block) when done.
    One instance is meant for one process (do not share it across ``fork``).
    """

    def __init__(self, path: str | os.PathLike[str], timeout: float = 120.0) -> None:
        self.path = Path(path)
        self._con: Any = None  # the sqlite3.Connection while open (None before and after)
        self.timeout = float(timeout)
        self._check_file()
        try:
            if self.path.parent and not self.path.parent.exists():
                self.path.parent.mkdir(parents=True, exist_ok=True)
            self._open()
        except StoreError:
            self.close()
            raise
        except OSError as exc:
            self.close()
            raise StoreError(f"{self.path}: cannot create the store ({exc.strerror or exc}); choose a writable "
                             f"--store") from None
        except sqlite3.DatabaseError as exc:
            self.close()
            raise StoreError(f"{self.path}: unreadable store ({exc}); the file is damaged or not a campaign store: "
                             f"restore it from a copy or use another --store") from None

    def _check_file(self):
        """Refuse, before SQLite touches it, what cannot be a store (and would be changed by it)."""
        p = self.path
        if p.is_dir():
            raise StoreError(f"{p}: is a directory, not a store file; give a file path such as {p / 'campaign.db'}")
        if p.exists():
            try:
                with open(p, "rb") as fh:
                    head = fh.read(len(_SQLITE_MAGIC))
            except OSError as exc:
                raise StoreError(f"{p}: cannot read the store ({exc.strerror})") from None
            if head and head != _SQLITE_MAGIC:
                raise StoreError(f"{p}: not an SQLite database (the file starts with {head[:8]!r}); it is not a "
                                 f"campaign store: use another --store")

    def _open(self):
        existed = self.path.exists() and self.path.stat().st_size > 0
        self._con = sqlite3.connect(str(self.path), timeout=self.timeout, isolation_level=None)
        self._con.row_factory = sqlite3.Row
        self._con.execute(f"PRAGMA busy_timeout = {int(self.timeout * 1000)}")
        if existed:
            self._check_schema()
        self._retry(lambda: self._con.execute("PRAGMA journal_mode = WAL").fetchone())
        # FULL: a committed run survives even an OS crash, not only a killed process
        self._con.execute("PRAGMA synchronous = FULL")
        self._con.execute("PRAGMA foreign_keys = ON")

        def create():
            with self._write() as con:
                for stmt in _SCHEMA.split(";"):
                    if stmt.strip():
                        con.execute(stmt)
                row = con.execute("SELECT value FROM meta WHERE key = 'schema_version'").fetchone()
                if row is None:
                    con.execute("INSERT INTO meta (key, value) VALUES ('schema_version', ?)", (str(SCHEMA_VERSION),))
                elif str(row[0]) != str(SCHEMA_VERSION):
                    raise StoreError(f"{self.path}: store schema version {row[0]}, this package reads and writes "
                                     f"version {SCHEMA_VERSION}; use another --store")

        self._retry(create)

    def _check_schema(self):
        """An existing file must be a sound store of ours: never add our tables to another database."""
        ok = self._retry(lambda: self._con.execute("PRAGMA quick_check").fetchone()[0])
        if ok != "ok":
            raise StoreError(f"{self.path}: damaged store (SQLite integrity check: {ok}); restore it from a copy or "
                             f"use another --store")
        tables = {r[0] for r in self._con.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
        tables.discard("sqlite_sequence")
        if not tables:  # an empty database (e.g. made by sqlite3 file.db ""): ours to create
            return
        if not _TABLES <= tables:
            shown = ", ".join(sorted(tables)[:6])
            raise StoreError(f"{self.path}: an SQLite database of another kind (tables {shown}), not a campaign "
                             f"store; use another --store")
        cols = {r[1] for r in self._con.execute("PRAGMA table_info(runs)")}
        missing = [c for c in RUN_COLUMNS if c not in cols]
        if missing:
            raise StoreError(f"{self.path}: its runs table lacks columns {', '.join(missing[:5])}: not a store of "
                             f"this package; use another --store")

    # -- plumbing -------------------------------------------------------------------------------
    def _retry(self, fn, attempts=50):
        # busy_timeout covers ordinary contention; the journal-mode switch and a few corner
        # cases can still report SQLITE_BUSY at once, so retry those briefly
        for i in range(attempts):
            try:
                return fn()
            except sqlite3.OperationalError as exc:
                if "locked" not in str(exc) and "busy" not in str(exc) or i == attempts - 1:
                    raise
                time.sleep(0.05 * (1 + i % 5))

    class _Tx:
        def __init__(self, store):
            self.con = store._con

        def __enter__(self):
            self.con.execute("BEGIN IMMEDIATE")  # take the write lock now: no upgrade deadlock
            return self.con

        def __exit__(self, exc_type, exc, tb):
            if exc_type is None:
                self.con.execute("COMMIT")
            else:
                self.con.execute("ROLLBACK")
            return False

    def _write(self):
        return ResultStore._Tx(self)

    def close(self) -> None:
        """Close the database connection."""
        if self._con is not None:
            self._con.close()
            self._con = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __repr__(self):
        return f"ResultStore({str(self.path)!r})"

    # -- campaigns and sessions -------------------------------------------------------------------
    @_guarded
    def register_campaign(self, name: str, config: dict[str, Any]) -> None:
        """Store (or update) the configuration of campaign ``name``."""
        text = _dumps(config)
        now = _now()

        def tx():
            with self._write() as con:
                con.execute(
                    "INSERT INTO campaigns (name, config, created_at, updated_at) VALUES (?, ?, ?, ?) "
                    "ON CONFLICT(name) DO UPDATE SET config = excluded.config, updated_at = excluded.updated_at",
                    (name, text, now, now))
        self._retry(tx)

    @_guarded
    def campaign_config(self, name: str) -> dict[str, Any] | None:
        """The stored configuration of campaign ``name`` (a dict), or None."""
        row = self._con.execute("SELECT config FROM campaigns WHERE name = ?", (name,)).fetchone()
        return None if row is None else self._json(row[0], f"campaign {name!r} config")

    @_guarded
    def campaigns(self) -> list:
        """Names of the campaigns in the store."""
        return [r[0] for r in self._con.execute("SELECT name FROM campaigns ORDER BY created_at, name")]

    @_guarded
    def start_session(self, campaign: str, *, command: str | None, machine: Any, executor: str,
                      n_planned: int) -> int:
        """Record the start of a campaign session; returns its id."""
        def tx():
            with self._write() as con:
                cur = con.execute(
                    "INSERT INTO sessions (campaign, command, machine, executor, started_at, n_planned) "
                    "VALUES (?, ?, ?, ?, ?, ?)", (campaign, command, _dumps(machine), executor, _now(), n_planned))
                return cur.lastrowid
        return self._retry(tx)

    @_guarded
    def finish_session(self, session_id: int, n_written: int) -> None:
        """Record the end of session ``session_id`` and how many runs it wrote."""
        def tx():
            with self._write() as con:
                con.execute("UPDATE sessions SET finished_at = ?, n_written = ? WHERE id = ?",
                            (_now(), int(n_written), session_id))
        self._retry(tx)

    @_guarded
    def sessions(self, campaign: str | None = None) -> list[dict[str, Any]]:
        """The recorded sessions (of ``campaign``, or all), oldest first."""
        q, args = "SELECT * FROM sessions", ()
        if campaign is not None:
            q, args = q + " WHERE campaign = ?", (campaign,)
        out = []
        for r in self._con.execute(q + " ORDER BY id", args):
            d = dict(r)
            d["machine"] = self._json(d["machine"], f"session {d['id']} machine")
            out.append(d)
        return out

    # -- runs -----------------------------------------------------------------------------------
    @_guarded
    def write(self, record: dict) -> bool:
        """Write one finished run (a dict with the keys of :data:`RUN_COLUMNS`) in a transaction.

        A ``done`` run is never overwritten: writing a run whose key is already done does
        nothing (another process got there first; runs are deterministic). A stored ``failed``
        run is replaced by the new record. Returns True if a row was inserted or replaced.
        """
        unknown = set(record) - set(RUN_COLUMNS)
        if unknown:
            raise ValueError(f"unknown run fields {sorted(unknown)}")
        missing = [k for k in _KEY + ("config", "status") if record.get(k) is None]
        if missing:
            raise ValueError(f"a run record needs {missing}")
        cols = list(RUN_COLUMNS)  # absent fields are NULL: a replaced failure keeps no stale value
        vals = [(_dumps(record[c]) if c in _JSON_COLUMNS and record.get(c) is not None else _clean(record.get(c)))
                for c in cols]
        cols.append("written_at")
        vals.append(_now())
        update = ", ".join(f"{c} = excluded.{c}" for c in cols if c not in _KEY)
        sql = (f"INSERT INTO runs ({', '.join(cols)}) VALUES ({', '.join('?' * len(cols))}) "
               f"ON CONFLICT (campaign, problem, algorithm, seed, budget_hash) DO UPDATE SET {update} "
               f"WHERE runs.status != 'done'")

        def tx():
            with self._write() as con:
                return con.execute(sql, vals).rowcount > 0
        return bool(self._retry(tx))

    @_guarded
    def done_keys(self, campaign: str) -> set:
        """``(problem, algorithm, seed, budget_hash)`` of every done run of ``campaign``."""
        rows = self._con.execute(
            "SELECT problem, algorithm, seed, budget_hash FROM runs WHERE campaign = ? AND status = 'done'",
            (campaign,))
        return {tuple(r) for r in rows}

    @_guarded
    def count(self, campaign: str | None = None, status: str | None = "done") -> int:
        """Number of stored runs (of ``campaign``, with ``status``; ``None``: any)."""
        q, args = "SELECT COUNT(*) FROM runs WHERE 1", []
        if campaign is not None:
            q += " AND campaign = ?"
            args.append(campaign)
        if status is not None:
            q += " AND status = ?"
            args.append(status)
        return int(self._con.execute(q, args).fetchone()[0])

    @_guarded
    def runs(self, campaign: str | None = None, *, problem: str | None = None, algorithm: str | None = None,
             status: str | None = "done", decode: bool = True) -> list[dict[str, Any]]:
        """Stored runs as dicts (JSON columns decoded), ordered by problem, algorithm, seed."""
        q, args = "SELECT * FROM runs WHERE 1", []
        for col, val in (("campaign", campaign), ("problem", problem), ("algorithm", algorithm), ("status", status)):
            if val is not None:
                q += f" AND {col} = ?"
                args.append(val)
        q += " ORDER BY campaign, problem, algorithm, seed, budget_hash"
        out = []
        for r in self._con.execute(q, args):
            d = dict(r)
            if decode:
                where = f"run id {d['id']} ({d['problem']} {d['algorithm']} seed {d['seed']})"
                for c in _JSON_COLUMNS:
                    if d.get(c) is not None:
                        d[c] = self._json(d[c], f"{where} column {c}")
                if d["status"] == "done":
                    self._check_done(d, where)
            out.append(d)
        return out

    def _json(self, text, where):
        try:
            return json.loads(text)
        except (TypeError, ValueError) as exc:
            raise StoreError(f"{self.path}: {where} is not valid JSON ({exc}); the row was edited by hand or damaged: "
                             f"delete the row (resume reruns it) or restore the file") from None

    def _check_done(self, d, where):
        """A done run must carry what the statistics read: a number best_f and a history table."""
        f = d.get("best_f")
        if isinstance(f, bool) or not isinstance(f, (int, float)):
            raise StoreError(f"{self.path}: {where} is done but its best_f is {f!r}, not a number; the row was "
                             f"edited by hand or damaged: delete the row (resume reruns it) or restore the file")
        h = d.get("history")
        if h is not None and not (isinstance(h, dict) and all(isinstance(h.get(k), list)
                                                               for k in ("n_gen", "n_evals", "best_f"))):
            raise StoreError(f"{self.path}: {where} has a history that is not {{n_gen, n_evals, best_f}} lists; "
                             f"delete the row (resume reruns it) or restore the file")

    @_guarded
    def integrity_check(self) -> str:
        """SQLite's ``PRAGMA integrity_check`` ('ok' for a sound file)."""
        return self._con.execute("PRAGMA integrity_check").fetchone()[0]


class _opened:
    """``with _opened(store_or_path) as st`` opens a path, or passes a ResultStore through."""

    def __init__(self, store):
        self.store = store
        self.own = not isinstance(store, ResultStore)

    def __enter__(self):
        if self.own:
            self.store = ResultStore(self.store)
        return self.store

    def __exit__(self, *exc):
        if self.own:
            self.store.close()
        return False
