"""The run store: one SQLite file for a folder of runs, written as each run goes.

Each run has its scenario (YAML), its channels (names and units), a time log (one row per
sample: the time [s] and the channel values as a float32 blob), events and surveys. The
database is in WAL mode and the writer groups its commits by wall time, a commit at least every
:data:`COMMIT_EVERY` seconds of wall clock (a quarter of a second), whatever the simulation's
speed: a run killed with SIGKILL keeps everything up to its last commit -- it loses at most the
last quarter second of wall time -- the file stays consistent, and the run is listed as
``interrupted`` (its writer's process is gone while it is still marked ``running``).
"""

from __future__ import annotations

import array
import json
import os
import sqlite3
import time
from datetime import UTC, datetime
from pathlib import Path

import numpy as np

__all__ = [
    "CHECKPOINT_EVERY",
    "COMMIT_EVERY",
    "LOG_READ_ROWS",
    "RunStore",
    "RunWriter",
    "StoreError",
]

#: Wall time between two commits of a running writer [s]: what a kill can lose at most.
COMMIT_EVERY = 0.25
#: Wall time between two checkpoints of a running run [s]: what a resumed run drills again.
CHECKPOINT_EVERY = 1.0
#: Log rows read from the store at a time by :meth:`RunStore.log`.
LOG_READ_ROWS = 20_000

_SCHEMA = """
CREATE TABLE IF NOT EXISTS runs (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    scenario TEXT NOT NULL,
    scenario_yaml TEXT NOT NULL,
    state TEXT NOT NULL,
    started_utc TEXT NOT NULL,
    ended_utc TEXT,
    pid INTEGER,
    host TEXT,
    summary TEXT,
    extra TEXT
);
CREATE TABLE IF NOT EXISTS channels (
    run_id INTEGER NOT NULL, idx INTEGER NOT NULL, name TEXT NOT NULL, unit TEXT NOT NULL,
    PRIMARY KEY (run_id, idx)
);
CREATE TABLE IF NOT EXISTS log (
    run_id INTEGER NOT NULL, t REAL NOT NULL, data BLOB NOT NULL
);
CREATE INDEX IF NOT EXISTS log_run_t ON log (run_id, t);
CREATE TABLE IF NOT EXISTS events (
    run_id INTEGER NOT NULL, t REAL NOT NULL, kind TEXT NOT NULL, message TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS surveys (
    run_id INTEGER NOT NULL, t REAL NOT NULL, md REAL, inc REAL, azi REAL, accepted INTEGER
);
CREATE TABLE IF NOT EXISTS checkpoints (
    run_id INTEGER PRIMARY KEY, t REAL NOT NULL, log_rowid INTEGER NOT NULL,
    event_rowid INTEGER NOT NULL, survey_rowid INTEGER NOT NULL, wall REAL NOT NULL,
    state BLOB NOT NULL
);
CREATE TABLE IF NOT EXISTS optimiser (
    run_id INTEGER NOT NULL, formation TEXT NOT NULL, wob REAL NOT NULL, rpm REAL NOT NULL,
    objective REAL, PRIMARY KEY (run_id, formation)
);
"""


class StoreError(RuntimeError):
    """A run store that cannot be opened or written: the folder, and why."""


def _utc_now() -> str:
    return datetime.now(UTC).isoformat(timespec="milliseconds").replace("+00:00", "Z")


def _alive(pid: int | None) -> bool:
    if not pid:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class RunStore:
    """A folder of runs: ``DIR/drillsim.sqlite``.

    Parameters
    ----------
    folder : str or Path
        Created if missing.
    """

    FILE = "drillsim.sqlite"

    def __init__(self, folder, *, create: bool = True):
        self.folder = Path(folder)
        self.path = self.folder / self.FILE
        if not create and not self.path.is_file():
            raise FileNotFoundError(
                f"no run store in {self.folder} (no {self.FILE}); 'drillsim run' makes one, "
                "--store names the folder"
            )
        if self.folder.exists() and not self.folder.is_dir():
            raise StoreError(f"the run store {self.folder} is a file, not a folder (--store)")
        #: The store's folder or file cannot be written (an archive, a read-only mount): it
        #: is opened for reading only, as a snapshot, and writing to it raises StoreError.
        self.read_only = self.path.is_file() and not (
            os.access(self.folder, os.W_OK) and os.access(self.path, os.W_OK)
        )
        self.db = None  # until a connection is made; closed by _close_failed if the open fails
        if self.read_only:
            try:
                # immutable: no -shm/-wal can be made in a folder that cannot be written
                self.db = sqlite3.connect(f"file:{self.path}?mode=ro&immutable=1", uri=True)
                self.db.execute("SELECT COUNT(*) FROM runs").fetchone()
            except sqlite3.Error as exc:
                self._close_failed()
                raise StoreError(
                    f"cannot read the run store in {self.folder} (read-only): {exc}"
                ) from None
            return
        if self.folder.exists() and not os.access(self.folder, os.W_OK):
            raise StoreError(
                f"cannot make a run store in {self.folder}: the folder is read-only "
                "(--store names another)"
            )
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
            self.db = sqlite3.connect(self.path, timeout=30.0)
            self.db.execute("PRAGMA journal_mode=WAL")
            self.db.execute("PRAGMA synchronous=NORMAL")
            self.db.executescript(_SCHEMA)
            self.db.commit()
        except (OSError, sqlite3.Error) as exc:
            self._close_failed()
            raise StoreError(f"cannot open the run store in {self.folder}: {exc}") from None

    def _close_failed(self) -> None:
        # a connection made before the open failed (a file that is not a database, a schema
        # that cannot be written) is closed, not left to the garbage collector with its file
        # handle (Python 3.13 warns of such a connection)
        if self.db is not None:
            self.db.close()
            self.db = None

    def close(self):
        """Close the store's connection (what was committed stays; a writer's uncommitted
        rows are the writer's to commit first)."""
        self.db.close()

    def __enter__(self) -> RunStore:
        """``with RunStore(folder) as store:`` closes the store at the block's end."""
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- writing -------------------------------------------------------------------------------
    def require_writable(self) -> None:
        """Raise StoreError if the store is read-only (:attr:`read_only`)."""
        if self.read_only:
            raise StoreError(
                f"the run store in {self.folder} is read-only (its folder or file cannot be "
                "written): a run needs a writable --store"
            )

    def new_run(self, scenario_name: str, scenario_yaml: str, channels, extra=None) -> RunWriter:
        """Register a run (state ``running``) and return its writer."""
        self.require_writable()
        cur = self.db.execute(
            "INSERT INTO runs (scenario, scenario_yaml, state, started_utc, pid, host, extra) "
            "VALUES (?, ?, 'running', ?, ?, ?, ?)",
            (
                scenario_name,
                scenario_yaml,
                _utc_now(),
                os.getpid(),
                os.uname().nodename,
                json.dumps(extra or {}),
            ),
        )
        run_id = int(cur.lastrowid)
        self.db.executemany(
            "INSERT INTO channels VALUES (?, ?, ?, ?)",
            [(run_id, i, n, u) for i, (n, u) in enumerate(channels)],
        )
        self.db.commit()
        return RunWriter(self, run_id, len(channels))

    # -- reading -------------------------------------------------------------------------------
    def runs(self) -> list[dict]:
        """All runs: id, scenario, state (running / finished / interrupted), times, the
        simulation's random seed, summary."""
        rows = self.db.execute(
            "SELECT id, scenario, state, started_utc, ended_utc, pid, summary, scenario_yaml, "
            "extra FROM runs ORDER BY id"
        ).fetchall()
        out = []
        for rid, scen, state, start, end, pid, summary, text, extra in rows:
            # the seed the run drilled with, as its writer recorded it (a drillsim run records
            # the scenario's, its default included), else the one its scenario text names
            seed = (json.loads(extra or "{}") or {}).get("seed")
            if not isinstance(seed, int):
                seed = _seed(text)
            if state == "running" and not _alive(pid):
                state = "interrupted"
            n = self.db.execute(
                "SELECT COUNT(*), MAX(t) FROM log WHERE run_id = ?", (rid,)
            ).fetchone()
            out.append(
                {
                    "run_id": rid,
                    "scenario": scen,
                    "state": state,
                    "started_utc": start,
                    "ended_utc": end,
                    "samples": int(n[0]),
                    "simulated_time_s": float(n[1] or 0.0),
                    "seed": seed,
                    "summary": json.loads(summary) if summary else None,
                }
            )
        return out

    def run(self, run_id: int) -> dict:
        """One run's record (raises ValueError for an unknown id)."""
        for r in self.runs():
            if r["run_id"] == int(run_id):
                r["scenario_yaml"] = self.db.execute(
                    "SELECT scenario_yaml FROM runs WHERE id = ?", (run_id,)
                ).fetchone()[0]
                r["extra"] = json.loads(
                    self.db.execute("SELECT extra FROM runs WHERE id = ?", (run_id,)).fetchone()[0]
                    or "{}"
                )
                return r
        raise ValueError(f"no run {run_id} in {self.path}")

    def channels(self, run_id: int) -> list[tuple[str, str]]:
        return [
            (n, u)
            for n, u in self.db.execute(
                "SELECT name, unit FROM channels WHERE run_id = ? ORDER BY idx", (run_id,)
            )
        ]

    def log(self, run_id: int):
        """The time log as a DataFrame indexed by simulated time [s], columns ``name [unit]``."""
        import pandas as pd

        chans = self.channels(run_id)
        cur = self.db.execute("SELECT t, data FROM log WHERE run_id = ? ORDER BY t", (run_id,))
        # a block of rows at a time: a long run's rows are never all Python objects at once
        # (the default well's log: 220 MB more at the peak read whole, 106 MB so)
        times, blocks = [], []
        while rows := cur.fetchmany(LOG_READ_ROWS):
            times.append(np.array([r[0] for r in rows], dtype=float))
            blocks.append(np.frombuffer(b"".join(r[1] for r in rows), dtype=np.float32))
        t = np.concatenate(times) if times else np.empty(0)
        data = (
            np.concatenate(blocks).reshape(t.size, len(chans))
            if times
            else np.empty((0, len(chans)), dtype=np.float32)
        )
        del blocks
        # column-major, as pandas lays out a frame it copies (each column contiguous), made
        # once here instead of a row-major copy and then pandas' own
        df = pd.DataFrame(
            data.astype(float, order="F"), columns=[f"{n} [{u}]" for n, u in chans], copy=False
        )
        df.index = pd.Index(t, name="time [s]")
        return df

    def events(self, run_id: int) -> list[tuple[float, str, str]]:
        return list(
            self.db.execute(
                "SELECT t, kind, message FROM events WHERE run_id = ? ORDER BY t", (run_id,)
            )
        )

    def surveys(self, run_id: int) -> list[tuple[float, float, float, float, int]]:
        return list(
            self.db.execute(
                "SELECT t, md, inc, azi, accepted FROM surveys WHERE run_id = ? ORDER BY md",
                (run_id,),
            )
        )

    def optimiser_results(self, run_id: int) -> dict:
        """Best setpoints the optimiser found per formation in a run.

        Returns ``{formation: {"wob": N, "rpm": rev/min, "objective": J}}``; raises
        ValueError for an unknown run, and for a run that recorded none (it was not drilled
        by the optimiser).
        """
        self.run(run_id)  # unknown id -> ValueError
        rows = self.db.execute(
            "SELECT formation, wob, rpm, objective FROM optimiser WHERE run_id = ?", (run_id,)
        ).fetchall()
        if not rows:
            raise ValueError(
                f"run {run_id} recorded no optimiser results (drilled with --driller roadmap, "
                "or stopped before the optimiser settled)"
            )
        return {f: {"wob": w, "rpm": r, "objective": j} for f, w, r, j in rows}

    def checkpoint(self, run_id: int) -> dict | None:
        """A run's last checkpoint: ``t`` [s], ``wall`` [s of wall time run before it],
        ``state`` (bytes), or None if it has none."""
        row = self.db.execute(
            "SELECT t, wall, state FROM checkpoints WHERE run_id = ?", (int(run_id),)
        ).fetchone()
        if row is None:
            return None
        return {"t": float(row[0]), "wall": float(row[1]), "state": bytes(row[2])}

    def reopen(self, run_id: int) -> RunWriter:
        """Take an interrupted run up again at its last checkpoint: what was recorded after
        it (and will be drilled again) is removed, the run is marked ``running`` by this
        process, and its writer returned.

        Raises
        ------
        ValueError
            Unknown run, a run that is finished or still running in a live process, or one
            without a checkpoint.
        """
        self.require_writable()
        info = self.run(run_id)
        if info["state"] != "interrupted":
            raise ValueError(
                f"run {run_id} is {info['state']}; only an interrupted run can be resumed"
            )
        row = self.db.execute(
            "SELECT log_rowid, event_rowid, survey_rowid FROM checkpoints WHERE run_id = ?",
            (int(run_id),),
        ).fetchone()
        if row is None:
            raise ValueError(
                f"run {run_id} has no checkpoint (it stopped before its first, or an earlier "
                "version of drillsim wrote it)"
            )
        log_id, event_id, survey_id = row
        self.db.execute("DELETE FROM log WHERE run_id = ? AND rowid > ?", (run_id, log_id))
        self.db.execute("DELETE FROM events WHERE run_id = ? AND rowid > ?", (run_id, event_id))
        self.db.execute("DELETE FROM surveys WHERE run_id = ? AND rowid > ?", (run_id, survey_id))
        self.db.execute(
            "UPDATE runs SET state = 'running', pid = ?, host = ?, ended_utc = NULL, "
            "summary = NULL WHERE id = ?",
            (os.getpid(), os.uname().nodename, run_id),
        )
        self.db.commit()
        return RunWriter(self, int(run_id), len(self.channels(run_id)))

    def integrity_ok(self) -> bool:
        return self.db.execute("PRAGMA integrity_check").fetchone()[0] == "ok"


class RunWriter:
    """Appends one run's samples, events and surveys; commits every ``commit_every`` seconds of
    wall time (:data:`COMMIT_EVERY`)."""

    def __init__(
        self, store: RunStore, run_id: int, n_channels: int, commit_every: float = COMMIT_EVERY
    ):
        self.store = store
        self.run_id = run_id
        self.n = n_channels
        self.commit_every = commit_every
        self._last_commit = time.monotonic()
        self._rows: list = []

    def sample(self, t: float, values) -> None:
        """One row of channel values at simulated time ``t`` [s]."""
        try:
            # the C cast to float32 that numpy's applies, without building an array (1 us of a
            # step); what array cannot take (a None for an absent value) goes through numpy,
            # which reads it as NaN
            blob = array.array("f", values).tobytes()
        except TypeError:
            blob = np.asarray(values, dtype=np.float32).tobytes()
        self._rows.append((self.run_id, float(t), blob))
        if time.monotonic() - self._last_commit >= self.commit_every:
            self.commit()

    def event(self, t: float, kind: str, message: str) -> None:
        self.store.db.execute(
            "INSERT INTO events VALUES (?, ?, ?, ?)", (self.run_id, float(t), kind, message)
        )

    def survey(self, t: float, md: float, inc: float, azi: float, accepted: bool) -> None:
        self.store.db.execute(
            "INSERT INTO surveys VALUES (?, ?, ?, ?, ?, ?)",
            (self.run_id, float(t), md, inc, azi, int(accepted)),
        )

    def optimiser(self, results: dict) -> None:
        """Record the optimiser's best setpoints per formation (see
        :meth:`RunStore.optimiser_results`)."""
        self.store.db.executemany(
            "INSERT OR REPLACE INTO optimiser VALUES (?, ?, ?, ?, ?)",
            [
                (self.run_id, name, float(v["wob"]), float(v["rpm"]), v.get("objective"))
                for name, v in results.items()
            ],
        )

    def commit(self) -> None:
        """Write the rows waiting and commit everything appended so far."""
        if self._rows:
            self.store.db.executemany("INSERT INTO log VALUES (?, ?, ?)", self._rows)
            self._rows = []
        self.store.db.commit()
        self._last_commit = time.monotonic()

    def checkpoint(self, t: float, wall: float, state: bytes) -> None:
        """Commit everything so far with the run's state at simulated time ``t`` [s] (after
        ``wall`` seconds of wall time), in one transaction: a resumed run starts from it."""
        if self._rows:
            self.store.db.executemany("INSERT INTO log VALUES (?, ?, ?)", self._rows)
            self._rows = []
        db = self.store.db

        def last(table):
            # rowids only grow: every row of this run written after the checkpoint has a
            # larger one than the table's largest now (an O(1) look-up, whatever the size)
            v = db.execute(f"SELECT MAX(rowid) FROM {table}")
            return int(v.fetchone()[0] or 0)

        db.execute(
            "INSERT OR REPLACE INTO checkpoints VALUES (?, ?, ?, ?, ?, ?, ?)",
            (self.run_id, float(t), last("log"), last("events"), last("surveys"), wall, state),
        )
        db.commit()
        self._last_commit = time.monotonic()

    def finish(self, state: str, summary: dict) -> None:
        """Close the run as ``finished`` (or another state) with its summary."""
        self.commit()
        self.store.db.execute(
            "UPDATE runs SET state = ?, ended_utc = ?, summary = ? WHERE id = ?",
            (state, _utc_now(), json.dumps(summary), self.run_id),
        )
        self.store.db.commit()


def _seed(scenario_text) -> int | None:
    """The simulation seed of a run's stored scenario (None if it gives none)."""
    import yaml

    try:
        data = yaml.safe_load(scenario_text or "") or {}
        seed = (data.get("simulation") or {}).get("seed")
    except (yaml.YAMLError, AttributeError):
        return None
    return int(seed) if isinstance(seed, int) else None
