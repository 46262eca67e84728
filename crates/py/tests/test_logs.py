"""Killed and interrupted logs open with the standard indexed MCAP reader.

`gaitmix demo` stopped by SIGINT finishes its log (summary, index, footer); a log left by
SIGKILL has none, and `gaitmix log recover` writes its complete copy. Both are read with the
Python `mcap` package's indexed path, `make_reader(f).iter_messages()`, which reads the footer,
the summary and the chunk indexes (pinned in requirements-dev.txt).
"""

import os
import pathlib
import signal
import subprocess
import time

import pytest
from mcap.reader import make_reader

REPO = pathlib.Path(__file__).resolve().parents[3]
EXE = REPO / "target" / "release" / "gaitmix"


@pytest.fixture(scope="module")
def exe():
    """The CLI of this checkout: the one scripts/test.sh's `cargo test` built (GAITMIX_EXE), or
    built here."""
    if "GAITMIX_EXE" in os.environ:
        return pathlib.Path(os.environ["GAITMIX_EXE"])
    subprocess.run(["cargo", "build", "--release", "--locked", "-q", "-p", "gaitmix"], cwd=REPO, check=True)
    return EXE


def walk_until_steps(exe, log, size=300_000):
    """Starts `gaitmix demo --quick --log LOG` and returns it once the log has grown to `size`
    bytes: a few steps, each flushed as compressed chunks."""
    child = subprocess.Popen(
        [str(exe), "demo", "--quick", "--log", str(log)],
        cwd=REPO,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    for _ in range(1200):
        time.sleep(0.1)
        if log.exists() and log.stat().st_size >= size:
            return child
    child.kill()
    raise AssertionError("the demo never walked")


def indexed_messages(path):
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        assert summary is not None and summary.chunk_indexes, "a summary with chunk indexes"
        topics = [channel.topic for _, channel, _ in reader.iter_messages()]
    return topics


def test_sigint_leaves_a_log_the_indexed_reader_opens(exe, tmp_path):
    log = tmp_path / "demo.mcap"
    child = walk_until_steps(exe, log)
    child.send_signal(signal.SIGINT)
    _, err = child.communicate(timeout=60)
    assert child.returncode == 130, err.decode()
    topics = indexed_messages(log)
    assert topics[0] == "/robot_description"
    assert "/step_events" in topics


def test_log_recover_makes_a_killed_log_indexed(exe, tmp_path):
    log = tmp_path / "killed.mcap"
    child = walk_until_steps(exe, log)
    child.kill()
    child.wait()
    with open(log, "rb") as f, pytest.raises(Exception):
        list(make_reader(f).iter_messages())
    out = tmp_path / "recovered.mcap"
    subprocess.run([str(exe), "log", "recover", str(log), str(out)], check=True, capture_output=True)
    topics = indexed_messages(out)
    assert topics[0] == "/robot_description"
    assert "/step_events" in topics
