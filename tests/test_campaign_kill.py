"""SIGKILL in the middle of a campaign, then --resume: the same results as a campaign never interrupted."""

import json
import os
import signal
import subprocess
import sys
import time

import h5py
import pytest

from fes.campaign.store import parts_dir
from fes.cli import main

from campaign_support import CLI_DB, ROOT, assert_same_results, run


def _wait_for_chunks(proc, parts, n: int, timeout: float) -> None:
    """Until the running campaign ``proc`` has written ``n`` chunks into ``parts``."""
    deadline = time.monotonic() + timeout
    while len(list(parts.glob("chunk-*.h5"))) < n:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "the campaign made no progress"
        time.sleep(0.05)


def test_sigkill_then_resume_equals_the_uninterrupted_campaign(tmp_path, capsys):
    out = tmp_path / "killed.h5"
    parts = parts_dir(out)
    cmd = [sys.executable, "-m", "fes.cli", "campaign", "run", "mc_slow", "-o", str(out), "--workers", "2",
           "--quiet", *CLI_DB]
    # its own session, so that the kill takes the driver and its workers at once, as a lost machine would
    proc = subprocess.Popen(cmd, cwd=ROOT, start_new_session=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        _wait_for_chunks(proc, parts, 4, 60)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    assert proc.returncode == -signal.SIGKILL
    assert not out.exists()
    shards = sorted(parts.glob("chunk-*.h5"))
    assert 4 <= len(shards) < 12  # killed in the middle
    for p in shards:  # every finished chunk is whole
        with h5py.File(p, "r") as f:
            assert f.attrs["format"] == "fes-results-shard"
    manifest = json.loads((parts / "manifest.json").read_text())
    assert manifest["n_chunks"] == 12 and len(manifest["chunks"]) <= len(shards)

    assert main(["campaign", "status", str(out)]) == 0
    assert "in progress" in capsys.readouterr().out
    # resumed on another executor (one worker): the provenance says who ran what
    assert main(["campaign", "run", "mc_slow", "-o", str(out), "--workers", "1", "--resume", *CLI_DB]) == 0
    line = capsys.readouterr().out
    assert "chunk(s) kept from before" in line and "25 runs (25 ok)" in line
    assert not parts.exists()
    with h5py.File(out) as f:
        prov = f["provenance"].attrs
        first, sessions, created = json.loads(prov["executor"]), json.loads(prov["sessions"]), prov["created"]
    assert first == {"executor": "processes", "workers": 2}  # the first session's, as before
    assert [x["executor"] for x in sessions] == [first, {"executor": "processes", "workers": 1}]
    assert sessions[0]["chunks_completed"] == len(shards) and sessions[0]["started"] <= created
    assert sessions[0]["chunks_completed"] + sessions[1]["chunks_completed"] == 12
    assert sessions[0]["runs_completed"] + sessions[1]["runs_completed"] == 25

    ref = tmp_path / "uninterrupted.h5"
    run("mc_slow", ref)
    assert_same_results(out, ref)


@pytest.mark.slow
def test_killed_again_and_again_at_random_moments_then_resumed(tmp_path):
    """Kills at random moments (planning, running, writing, merging), each followed by --resume."""
    import random

    rng = random.Random(2026)
    out = tmp_path / "again.h5"
    cmd = [sys.executable, "-m", "fes.cli", "campaign", "run", "mc_slow", "-o", str(out), "--workers", "2",
           "--quiet", *CLI_DB]
    for attempt in range(8):
        proc = subprocess.Popen(cmd + (["--resume"] if attempt else []), cwd=ROOT, start_new_session=True,
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        try:
            proc.wait(timeout=rng.uniform(0.5, 4.0))
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
        else:
            assert proc.returncode == 0, proc.stderr.read()
        if out.exists() and not parts_dir(out).exists():
            break
    assert main(["campaign", "run", "mc_slow", "-o", str(out), "--workers", "2", "--resume", "--quiet",
                 *CLI_DB]) == 0
    assert not parts_dir(out).exists() and not list(tmp_path.glob(".again.h5.*.tmp"))
    ref = tmp_path / "uninterrupted.h5"
    run("mc_slow", ref)
    assert_same_results(out, ref)


@pytest.mark.parametrize("executor", [["--workers", "2"], ["--dask-local", "2"]], ids=["processes", "dask"])
def test_ctrl_c_gives_one_line_keeps_the_chunks_and_resumes(executor, tmp_path, capsys):
    """Ctrl-C at a terminal reaches the driver and every worker of its process group (local processes, and a
    LocalCluster's): the driver's one line, exit 130, no worker's traceback, and the finished chunks kept."""
    if executor[0] == "--dask-local":
        pytest.importorskip("distributed")
    out = tmp_path / "interrupted.h5"
    parts = parts_dir(out)
    cmd = [sys.executable, "-m", "fes.cli", "campaign", "run", "mc_slow", "-o", str(out), *executor, "--quiet",
           *CLI_DB]
    # its own process group, as a terminal's foreground job, and SIGINT's default action (pytest's runner
    # may have been started with it ignored, which children would inherit)
    proc = subprocess.Popen(cmd, cwd=ROOT, start_new_session=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        _wait_for_chunks(proc, parts, 2, 120)
        os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "KeyboardInterrupt" not in err, err
    assert err.strip().splitlines()[-1].startswith("fes campaign run: interrupted; the finished chunks are kept")
    assert len(list(parts.glob("chunk-*.h5"))) >= 2 and not out.exists()
    assert main(["campaign", "run", "mc_slow", "-o", str(out), "--workers", "2", "--resume", *CLI_DB]) == 0
    assert "chunk(s) kept from before" in capsys.readouterr().out
