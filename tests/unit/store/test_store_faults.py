"""Store faults: a store that is a file, a full disk, two processes writing one store, a reader
while a run writes. A clear error or correct concurrent behaviour, and the store passes
``PRAGMA integrity_check`` afterwards."""

import sqlite3
import subprocess
import sys
import time

import pytest
import yaml
from typer.testing import CliRunner

from drillsim.cli import app
from drillsim.io.exports import export_log
from drillsim.runner import make_runner
from drillsim.store import RunStore, StoreError


def test_a_store_that_is_a_file_is_a_clear_error(tmp_path):
    path = tmp_path / "not-a-folder"
    path.write_text("x")
    with pytest.raises(StoreError, match="is a file, not a folder"):
        RunStore(path)
    res = CliRunner().invoke(app, ["run", "short", "--no-exports", "--store", str(path)])
    assert res.exit_code == 2 and "is a file, not a folder" in " ".join(res.output.split())
    res = CliRunner().invoke(app, ["runs", "--store", str(path)])
    assert res.exit_code == 2


@pytest.mark.parametrize("writable", [True, False], ids=["writable", "read-only"])
def test_a_file_that_is_no_database_is_a_clear_error_and_its_connection_closed(
    tmp_path, monkeypatch, writable
):
    # sqlite opens any file and fails at the first statement: the error names the store, and
    # the connection it made is closed there, not left open until the garbage collector
    import drillsim.store.sqlite as sqlite_store

    (tmp_path / RunStore.FILE).write_bytes(b"not a database, " * 64)
    made, real_connect = [], sqlite3.connect

    def connect(*args, **kwargs):
        made.append(real_connect(*args, **kwargs))
        return made[-1]

    monkeypatch.setattr(sqlite_store.sqlite3, "connect", connect)
    monkeypatch.setattr(sqlite_store.os, "access", lambda *a: writable)
    with pytest.raises(StoreError, match=r"cannot (open|read) the run store"):
        RunStore(tmp_path)
    assert len(made) == 1
    with pytest.raises(sqlite3.ProgrammingError, match="closed"):
        made[0].execute("SELECT 1")


def test_a_store_closes_at_the_end_of_a_with_block(tmp_path):
    with RunStore(tmp_path) as store:
        store.new_run("demo", "x", [("a", "m")]).finish("finished", {})
    with pytest.raises(sqlite3.ProgrammingError, match="closed"):
        store.runs()


def test_a_full_disk_stops_the_run_and_keeps_what_was_committed(tmp_path):
    r = make_runner("short", tmp_path)
    r.start()
    for _ in range(300):
        r.step()
    r.writer.commit()
    db = r.store.db
    pages = db.execute("PRAGMA page_count").fetchone()[0]
    db.execute(f"PRAGMA max_page_count = {pages + 2}")  # the disk fills a few pages on
    with pytest.raises(sqlite3.OperationalError, match="full"):
        for _ in range(20_000):
            r.step()
            r.writer.commit()
    r.store.close()
    rs = RunStore(tmp_path, create=False)
    try:
        assert rs.integrity_ok()
        log = rs.log(1)
        assert len(log) >= 300  # the committed samples are all there
        assert log.index.is_monotonic_increasing
        assert rs.runs()[0]["state"] in ("running", "interrupted")
    finally:
        rs.close()


def _run_in_process(store, scenario):
    return subprocess.Popen(
        [
            sys.executable,
            "-m",
            "drillsim.cli",
            "run",
            str(scenario),
            "--driller",
            "roadmap",  # what is tested is the store's sharing, not the driller
            "--no-exports",
            "--store",
            str(store),
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )


def test_two_processes_writing_one_store_and_a_reader_beside_them(tmp_path, short_55m):
    # the 55 m well: what is tested is the sharing, through its connections and to TD
    scenario = tmp_path / "short-55m.yaml"
    scenario.write_text(yaml.safe_dump(short_55m))
    store = tmp_path / "store"
    procs = [_run_in_process(store, scenario), _run_in_process(store, scenario)]
    t0 = time.perf_counter()
    sizes = []
    while any(p.poll() is None for p in procs):  # read while they write
        assert time.perf_counter() - t0 < 300
        try:
            rs = RunStore(store, create=False)
        except FileNotFoundError:
            time.sleep(0.1)
            continue
        try:
            runs = rs.runs()
            if runs:
                sizes.append(len(rs.log(runs[0]["run_id"])))
                export_log(rs, runs[0]["run_id"], "csv", tmp_path / "during.csv")
        finally:
            rs.close()
        time.sleep(0.3)
    for p in procs:
        err = p.stderr.read()
        p.stderr.close()
        assert p.returncode == 0, err
    assert sizes == sorted(sizes) and len(sizes) >= 2  # the log only grows under the reader
    rs = RunStore(store, create=False)
    try:
        runs = rs.runs()
        assert [r["state"] for r in runs] == ["finished", "finished"]
        assert rs.integrity_ok()
        a, b = rs.log(runs[0]["run_id"]), rs.log(runs[1]["run_id"])
        # the same scenario and seed in two processes at once: the same log
        assert a.equals(b)
    finally:
        rs.close()


@pytest.fixture
def read_only(tmp_path):
    """Make a folder read-only: by its mode for a user, by a read-only bind mount for root
    (root writes through any mode); skip where neither can be done."""
    import os

    made = []

    def make(folder):
        if os.geteuid() != 0:
            for p in folder.iterdir():
                p.chmod(0o444)
            folder.chmod(0o555)
            made.append(("chmod", folder))
            return folder
        target = tmp_path / f"ro-{len(made)}"
        target.mkdir()
        ok = subprocess.run(["mount", "--bind", str(folder), str(target)], capture_output=True)
        if ok.returncode != 0:
            pytest.skip("running as root without the right to mount: no read-only folder")
        made.append(("mount", target))
        ro = subprocess.run(["mount", "-o", "remount,bind,ro", str(target)], capture_output=True)
        if ro.returncode != 0:
            pytest.skip("running as root without the right to remount read-only")
        return target

    yield make
    for how, p in made:
        if how == "mount":
            subprocess.run(["umount", str(p)], capture_output=True)
        else:
            p.chmod(0o755)
            for q in p.iterdir():
                q.chmod(0o644)


def test_a_read_only_store_is_read_and_refuses_a_run(tmp_path, read_only, short_55m):
    src = tmp_path / "store"
    scenario = tmp_path / "short-55m.yaml"  # a run to TD, what the store keeps of it
    scenario.write_text(yaml.safe_dump(short_55m))
    res = CliRunner().invoke(
        app, ["run", str(scenario), "--driller", "roadmap", "--no-exports", "--store", str(src)]
    )
    assert res.exit_code == 0, res.output
    ro = read_only(src)
    store = RunStore(ro)
    assert store.read_only
    assert store.runs()[0]["state"] == "finished"
    assert len(store.log(1)) > 1000  # the whole log reads
    with pytest.raises(StoreError, match="read-only"):
        store.new_run("x", "name: x\n", [("a", "m")])
    assert store.integrity_ok()
    store.close()
    res = CliRunner().invoke(app, ["run", "short", "--no-exports", "--store", str(ro)])
    assert res.exit_code == 2 and "read-only" in " ".join(res.output.split())
    res = CliRunner().invoke(
        app, ["export", "1", "--store", str(ro), "-o", str(tmp_path / "log.csv")]
    )
    assert res.exit_code == 0 and (tmp_path / "log.csv").stat().st_size > 10_000


def test_a_read_only_empty_folder_is_a_clear_error(tmp_path, read_only):
    empty = tmp_path / "empty"
    empty.mkdir()
    (empty / "keep").write_text("")
    ro = read_only(empty)
    with pytest.raises(StoreError, match="read-only"):
        RunStore(ro)


def test_an_interrupted_run_is_kept_when_its_summary_cannot_be_made(tmp_path, monkeypatch):
    # a stop at any moment must leave the run interrupted with its samples, even if a sum in
    # the summary fails on the half-drilled hole; a finished run's failure is still raised
    r = make_runner("short", tmp_path)
    r.start()
    for _ in range(200):
        r.step()

    def broken():
        raise ValueError("md must be in range")

    monkeypatch.setattr(r.simulator, "tortuosity", broken)
    summary = r.finish("interrupted")
    assert "ValueError" in summary["summary_error"]
    rs = RunStore(tmp_path, create=False)
    try:
        info = rs.runs()[0]
        assert info["state"] == "interrupted"
        assert len(rs.log(info["run_id"])) >= 200
    finally:
        rs.close()
    r2 = make_runner("short", tmp_path / "b")
    r2.start()
    monkeypatch.setattr(r2.simulator, "tortuosity", broken)
    with pytest.raises(ValueError, match="md must be"):
        r2.finish("finished")
