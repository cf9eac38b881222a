"""Helpers for the workflow tests: run Snakemake on this checkout in a scratch folder."""
import os
import re
import subprocess
import sys
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[2]
SNAKEFILE = REPO / "Snakefile"
FAKE = Path(__file__).resolve().parent / "fake_simulator.py"


def snakemake(workdir, *args, env=None, timeout=900):
    """Run `python -m snakemake -s <repo>/Snakefile -d workdir ARGS`; returns CompletedProcess."""
    cmd = [sys.executable, "-m", "snakemake", "-s", str(SNAKEFILE), "-d", str(workdir), *map(str, args)]
    e = {k: v for k, v in os.environ.items() if not k.startswith("PANELSIM_")}
    e.update(env or {})
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=e, cwd=workdir)


def job_counts(output: str) -> dict:
    """{rule: count} from the first 'Job stats' table of Snakemake's output."""
    m = re.search(r"Job stats:\n.*?\n-+\s+-+\n(.*?)\n\s*\n", output, re.S)
    if not m:
        return {}
    out = {}
    for line in m.group(1).splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit() and parts[0] != "total":
            out[parts[0]] = int(parts[1])
    return out


def write_preset_config(path, name, sweeps, numerics=None, results_dir="res"):
    """A config file that adds and selects preset `name` (merged over config.yaml)."""
    preset = {"results_dir": results_dir, "sweeps": sweeps}
    if numerics:
        preset["numerics"] = numerics
    cfg = {"preset": name, "presets": {name: preset}}
    Path(path).write_text(yaml.safe_dump(cfg))
    return path


def fake_env(**extra):
    return {"PANELSIM_WORKFLOW_SIMULATOR": f"{FAKE}:simulate", **extra}
