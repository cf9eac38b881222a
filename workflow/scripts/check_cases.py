"""Snakemake script: every case file against its case id and the config -> the flag file.

A bad file (unreadable, truncated, or holding another case) gives one line naming it in the log,
is moved to cases/rejected/<case>.<timestamp>.rejected.nc and fails the job: gather does not run,
sweep.nc keeps its content but is marked out of date, and the next run, whatever its target,
re-simulates those cases (docs/method.md §8.2).
"""
import sys
from pathlib import Path

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821
import _wf  # noqa: E402

log = _wf.setup(snakemake, "check_cases")  # noqa: F821
sm = snakemake  # noqa: F821
_wf.check_case_files_or_exit(log, sm, list(sm.input))
Path(sm.output[0]).write_text(f"{len(sm.input)} case files match their ids and the config\n")
log.info("%d case files match their ids and the config", len(sm.input))
