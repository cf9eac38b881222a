"""Shared set-up of the workflow scripts (imported after `sys.path.insert(0, snakemake.scriptdir)`).

``setup(snakemake)`` pins every thread pool to the job's ``threads`` (before numba/BLAS are
imported) and logs to ``snakemake.log[0]``. panelsim is the installed one (``pip install .`` or
``pip install -e .``), as in the Snakefile.
"""
import atexit
import importlib.util
import logging
import os
import signal
import socket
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
    """Check case files against their ids and the config (panelsim.study.gather.check_case_files);
    log one line per bad file (moved to the rejected folder) and exit 1 if any is bad."""
    from panelsim.study.gather import check_case_files

    errors = check_case_files(paths, list(sm.params.case_ids), dict(sm.params.cases),
                              dict(sm.params.numerics), rejected_dir=sm.params.rejected)
    if errors:
        for line in errors:
            log.error("%s", line)
        log.error("%d case file(s) rejected; run snakemake again (the same command, whatever its "
                  "target) to re-simulate them", len(errors))
        sys.exit(1)


# ---- running jobs: one pid file each, so that a later run sees the jobs of a killed one --------
# After SIGKILL of Snakemake its jobs keep running (orphans). A later run must not simulate the
# same cases at the same time: common.smk refuses to start while a pid file names a live process
# on this host (jobs on other hosts, e.g. under SLURM, cannot be checked from here).

def _start_time(pid):
    """The process's start time in clock ticks since boot (/proc/<pid>/stat field 22), or None
    where /proc is missing: with the pid it names one process (a pid is reused, this pair not)."""
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return int(fh.read().rsplit(")", 1)[1].split()[19])
    except (OSError, ValueError, IndexError):
        return None


def register_job(folder, name):
    """Write ``folder/<name>.pid`` ("pid host name start-time") for this process and remove it
    when the process ends (normal exit, an exception, SIGTERM or SIGINT; after SIGKILL the file
    stays and names a dead process, which live_jobs ignores and removes)."""
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, f"{name}.pid")
    tmp = f"{path}.{os.getpid()}.tmp"
    with open(tmp, "w") as fh:
        fh.write(f"{os.getpid()} {socket.gethostname()} {name} {_start_time(os.getpid()) or '-'}\n")
    os.replace(tmp, path)

    def remove():
        try:
            with open(path) as fh:
                mine = fh.read().split()[:1] == [str(os.getpid())]
            if mine:
                os.remove(path)
        except OSError:
            pass

    atexit.register(remove)
    for sig in (signal.SIGTERM, signal.SIGINT):   # Snakemake stops its jobs with these
        signal.signal(sig, lambda signum, frame: sys.exit(128 + signum))
    return path


def _alive(pid, start):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:     # someone else's process: alive
        pass
    now = _start_time(pid)
    return start in (None, "-") or now is None or str(now) == str(start)


def live_jobs(folder):
    """[(name, pid)] of the pid files in ``folder`` whose process runs on this host; pid files of
    dead processes (a job killed with SIGKILL) are removed."""
    out = []
    try:
        names = sorted(os.listdir(folder))
    except OSError:
        return out
    host = socket.gethostname()
    for fname in names:
        if not fname.endswith(".pid"):
            continue
        path = os.path.join(folder, fname)
        try:
            with open(path) as fh:
                parts = fh.read().split()
            pid, job_host, name = int(parts[0]), parts[1], parts[2]
            start = parts[3] if len(parts) > 3 else None
        except (OSError, ValueError, IndexError):
            continue
        if job_host != host:
            continue
        if _alive(pid, start):
            out.append((name, pid))
        else:
            try:
                os.remove(path)
            except OSError:
                pass
    return out


def live_jobs_message(jobs, folder):
    """One line: which jobs still run, and what to do."""
    listed = ", ".join(f"{name} (pid {pid})" for name, pid in jobs[:8])
    more = f" and {len(jobs) - 8} more" if len(jobs) > 8 else ""
    pids = " ".join(str(pid) for _, pid in jobs)
    return (f"panelsim: {len(jobs)} job(s) of an earlier Snakemake run (killed?) still running on "
            f"this host: {listed}{more}; not starting, so that they are not simulated twice at "
            f"once: wait for them to finish (or stop them: kill {pids}), then run the same "
            f"command again (pid files in {folder})")
