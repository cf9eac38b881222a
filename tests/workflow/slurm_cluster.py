"""A throw-away single-node SLURM cluster for tests (wraps workflow/scripts/start_local_slurm.sh).

    with local_slurm(state_dir) as env:   # env: os.environ + SLURM_CONF
        subprocess.run([... "sbatch" ...], env=env)

Raises SlurmUnavailable (the caller skips) when the cluster cannot be started here: not root,
packages missing and not installable, or a real slurm.conf already present.
"""
import contextlib
import os
import subprocess
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[2] / "workflow" / "scripts" / "start_local_slurm.sh"


class SlurmUnavailable(RuntimeError):
    pass


@contextlib.contextmanager
def local_slurm(state_dir, timeout=600):
    state_dir = Path(state_dir)
    if os.name != "posix" or not hasattr(os, "geteuid") or os.geteuid() != 0:
        raise SlurmUnavailable("starting munged/slurmctld/slurmd needs root")
    r = subprocess.run(["bash", str(SCRIPT), "start", str(state_dir)], capture_output=True, text=True,
                       timeout=timeout)
    if r.returncode == 77:
        raise SlurmUnavailable(r.stderr.strip().splitlines()[-1] if r.stderr.strip() else "unavailable")
    try:
        if r.returncode != 0:
            raise RuntimeError(f"local SLURM cluster failed to start:\n{r.stdout}\n{r.stderr}")
        env = dict(os.environ)
        for line in r.stdout.splitlines():
            if line.startswith("export SLURM_CONF="):
                env["SLURM_CONF"] = line.split("=", 1)[1]
        yield env
    finally:
        subprocess.run(["bash", str(SCRIPT), "stop", str(state_dir)], capture_output=True, text=True,
                       timeout=120)
