"""Jobs of a killed Snakemake run (issue 20 §2): after SIGKILL of Snakemake its simulate jobs keep
running. The next run must not remove the lock and simulate the same cases beside them: each
simulate job keeps a pid file in <results>/jobs/ while it runs, and a run refuses to start while
one names a live process on this host, naming the jobs. A `sleep` stands in for an orphan."""
import os
import socket
import subprocess
import sys
import time

import pytest

from workflow_helpers import SNAKEFILE, fake_env, snakemake, write_preset_config

pytestmark = pytest.mark.workflow

SWEEP = {"b": {"Li": [0.08, 0.4], "A_star": [0.5], "f": [1.0], "DC": [1.0]}}
NUM = {"N": 20, "N_step": 20, "max_cycles": 3, "tolerance": 0.01}
CASE = "Li0.080_f1.00_DC1.00_A0.50_N20_S20"


def _dead_pid():
    p = subprocess.Popen(["true"])
    p.wait()
    return p.pid


def _orphan(workdir):
    """A live process registered as the simulate job of CASE (the pid file format of
    workflow/scripts/_wf.py: pid, host, case; the start time is optional)."""
    proc = subprocess.Popen(["sleep", "120"])
    jobs = workdir / "res" / "jobs"
    jobs.mkdir(parents=True, exist_ok=True)
    (jobs / f"{CASE}.pid").write_text(f"{proc.pid} {socket.gethostname()} {CASE}\n")
    return proc


def _killed_snakemake_lock(workdir):
    """The lock a SIGKILLed Snakemake leaves, with the owner record of common.smk."""
    locks = workdir / ".snakemake" / "locks"
    locks.mkdir(parents=True, exist_ok=True)
    # Snakemake's format: one locked path per line (its outputs, as the DAG names them)
    (locks / "0.output.lock").write_text(f"res/cases/{CASE}.nc\n")
    (locks / "panelsim.owner").write_text(f"{socket.gethostname()} {_dead_pid()}\n")
    return locks


@pytest.mark.parametrize("lock", [True, False], ids=["stale-lock", "after-unlock"])
def test_run_refuses_to_start_beside_live_jobs_of_a_killed_run(workdir, lock):
    cfg = write_preset_config(workdir / "tiny.yaml", "tiny", SWEEP, NUM)
    orphan = _orphan(workdir)
    try:
        if lock:
            _killed_snakemake_lock(workdir)
        r = snakemake(workdir, "-j2", "--configfile", cfg, env=fake_env(), timeout=300)
        out = r.stdout + r.stderr
        assert r.returncode != 0, out[-3000:]
        lines = [line for line in out.splitlines() if "still running on this host" in line]
        assert lines and f"{CASE} (pid {orphan.pid})" in lines[0], out[-3000:]
        assert "removed the lock" not in out
        assert not list((workdir / "res" / "cases").glob("Li*.nc"))    # nothing simulated
        if lock:    # kept: Snakemake itself refuses, after the line naming the jobs
            assert (workdir / ".snakemake" / "locks" / "0.output.lock").exists()
    finally:
        orphan.kill()
        orphan.wait()
    # the orphan is gone: the same command removes the stale lock (if any) and runs
    r = snakemake(workdir, "-j2", "--configfile", cfg, env=fake_env(), timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    assert ("removed the lock left by Snakemake process" in r.stderr) == lock
    assert len(list((workdir / "res" / "cases").glob("Li*.nc"))) == 2
    assert not list((workdir / "res" / "jobs").iterdir())     # the dead job's file was dropped


def test_simulate_job_keeps_a_pid_file_while_it_runs(workdir):
    cfg = write_preset_config(workdir / "tiny.yaml", "tiny", SWEEP, NUM)
    env = {k: v for k, v in os.environ.items() if not k.startswith("PANELSIM_")}
    env.update(fake_env(PANELSIM_FAKE_SLEEP="4"))
    proc = subprocess.Popen([sys.executable, "-m", "snakemake", "-s", str(SNAKEFILE), "-d",
                             str(workdir), "-j1", "--configfile", str(cfg)], cwd=workdir,
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    jobs = workdir / "res" / "jobs"
    seen = None
    t0 = time.time()
    while time.time() - t0 < 240 and seen is None and proc.poll() is None:
        files = list(jobs.glob("*.pid")) if jobs.exists() else []
        if files:
            seen = files[0].read_text().split()
        time.sleep(0.1)
    assert proc.wait(timeout=300) == 0
    assert seen is not None, "no pid file seen while the job ran"
    pid, host, case = int(seen[0]), seen[1], seen[2]
    assert host == socket.gethostname() and case in {CASE, "Li0.400_f1.00_DC1.00_A0.50_N20_S20"}
    assert pid != proc.pid
    assert not list(jobs.glob("*.pid"))            # removed when the job ended
