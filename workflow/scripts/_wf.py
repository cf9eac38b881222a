"""Shared set-up of the workflow scripts (imported after `sys.path.insert(0, snakemake.scriptdir)`).

``setup(snakemake)`` pins every thread pool to the job's ``threads`` (before numba/BLAS are
imported) and logs to ``snakemake.log[0]``. panelsim is the installed one (``pip install .`` or
``pip install -e .``), as in the Snakefile.
"""
import importlib.util
import logging
import os
import sys
from pathlib import Path

THREAD_VARS = ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
               "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS")

#: Test hook: "path/to/module.py:function" replaces panelsim.simulate (used by tests/workflow with
#: a fast synthetic simulator). Unset in normal use.
SIMULATOR_ENV = "PANELSIM_WORKFLOW_SIMULATOR"


def setup(snakemake, name=None):
    n = str(max(1, int(getattr(snakemake, "threads", 1) or 1)))
    for var in THREAD_VARS:
        os.environ[var] = n
    if "numba" in sys.modules:  # too late to pin numba's pool via the environment
        try:
            import numba
            numba.set_num_threads(int(n))
        except Exception:
            pass
    logfile = snakemake.log[0] if len(snakemake.log) else None
    handlers = [logging.StreamHandler(sys.stderr)]
    if logfile:
        Path(logfile).parent.mkdir(parents=True, exist_ok=True)
        handlers.append(logging.FileHandler(logfile, mode="w"))
    logging.basicConfig(level=logging.INFO, handlers=handlers, force=True,
                        format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    log = logging.getLogger(name or "workflow")
    early = [m for m in ("numpy", "numba") if m in sys.modules]
    log.info("threads=%s (%s)%s", n, ", ".join(THREAD_VARS),
             f"; already imported before set-up: {', '.join(early)}" if early else "")
    return log


def setup_plain(name):
    """Logging to stderr (the rule redirects it to its log) for scripts run as commands."""
    logging.basicConfig(level=logging.INFO, stream=sys.stderr, force=True,
                        format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    log = logging.getLogger(name)
    log.info("threads: %s", ", ".join(f"{v}={os.environ.get(v, '-')}" for v in THREAD_VARS[:3]))
    return log


def simulator():
    """panelsim.simulate, or the test hook named by $PANELSIM_WORKFLOW_SIMULATOR."""
    spec = os.environ.get(SIMULATOR_ENV)
    if spec:
        path, _, func = spec.rpartition(":")
        mspec = importlib.util.spec_from_file_location("_panelsim_test_simulator", path)
        mod = importlib.util.module_from_spec(mspec)
        mspec.loader.exec_module(mod)
        return getattr(mod, func), spec
    import panelsim
    return panelsim.simulate, "panelsim.simulate"


def check_case_files_or_exit(log, sm, paths):
    """Check case files against their ids and the config (panelsim.gather.check_case_files);
    log one line per bad file (moved to the rejected folder) and exit 1 if any is bad."""
    from panelsim.gather import check_case_files

    errors = check_case_files(paths, list(sm.params.case_ids), dict(sm.params.cases),
                              dict(sm.params.numerics), rejected_dir=sm.params.rejected)
    if errors:
        for line in errors:
            log.error("%s", line)
        log.error("%d case file(s) rejected; run snakemake again (the same command, whatever its "
                  "target) to re-simulate them", len(errors))
        sys.exit(1)
