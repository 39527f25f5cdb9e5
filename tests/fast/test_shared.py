"""The shared helpers: atomic writes, checked paths, provenance, the in-process sweep."""

import io
import json
import os

import pytest
from blank_traffic.spec import ModelError
from blank_traffic.support.output import (
    atomic_path,
    check_writable,
    provenance,
    set_command,
    write_json,
    write_text,
)
from blank_traffic.support.progress import Progress
from blank_traffic.support.sweep import check_scheduler, sweep

from blank_traffic import __version__


def test_write_json_replaces_whole_file(tmp_path):
    path = tmp_path / "out.json"
    write_text(path, "old\n")
    write_json(path, {"x": "1/2"})
    assert json.loads(path.read_text()) == {"x": "1/2"}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.json"]


def test_written_file_gets_umask_mode(tmp_path):
    old = os.umask(0o022)
    try:
        write_text(tmp_path / "new.txt", "x")
    finally:
        os.umask(old)
    assert (tmp_path / "new.txt").stat().st_mode & 0o777 == 0o644


def test_failed_write_leaves_old_file_and_no_temp(tmp_path):
    path = tmp_path / "out.json"
    write_text(path, "old\n")
    with pytest.raises(RuntimeError), atomic_path(path) as temp:
        with open(temp, "w") as handle:
            handle.write("half")
        raise RuntimeError("killed")
    assert path.read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.json"]


def test_check_writable_names_option(tmp_path):
    with pytest.raises(ModelError, match=r"^--json .*does not exist"):
        check_writable(tmp_path / "missing" / "x.json", "--json")
    with pytest.raises(ModelError, match="is a folder"):
        check_writable(tmp_path, "--png")
    check_writable(tmp_path / "x.json", "--json")
    assert not (tmp_path / "x.json").exists()


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write anywhere")
def test_check_writable_read_only_folder(tmp_path):
    folder = tmp_path / "ro"
    folder.mkdir(mode=0o500)
    with pytest.raises(ModelError, match="not writable"):
        check_writable(folder / "x.json", "--json")


def test_provenance_records_version_and_command():
    set_command(["fd", "--a", "1/2", "--json", "a b.json"])
    record = provenance()
    assert record["version"] == __version__
    assert record["command"] == "blank-traffic fd --a 1/2 --json 'a b.json'"
    assert "arXiv:math/0408240" in record["paper"]


def square(n: int) -> int:
    return n * n


def test_sweep_in_process_keeps_job_order():
    assert sweep(square, [3, 1, 2]) == [9, 1, 4]
    assert sweep(square, []) == []


@pytest.mark.parametrize("bad", ["localhost", "tcp://", 8786])
def test_bad_scheduler_refused(bad):
    with pytest.raises(ModelError, match="--scheduler"):
        check_scheduler(bad)


class Terminal(io.StringIO):
    def isatty(self):
        return True


def test_progress_draws_only_on_terminal_after_delay():
    quiet, shown = io.StringIO(), Terminal()
    with Progress(4, "x", quiet, delay=0) as bar:
        bar.update(4)
    with Progress(4, "x", shown, delay=0) as bar:
        bar.update(2)
    with Progress(4, "x", Terminal(), delay=3600) as bar:
        bar.update(4)
        assert not bar.drawn
    assert quiet.getvalue() == ""
    assert "50% 2/4" in shown.getvalue() and shown.getvalue().endswith("\n")
