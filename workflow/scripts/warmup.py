"""Compile and cache panelsim's numba kernels once, then write the flag file.

Run by rule numba_warmup as a plain command (a `shell:` rule, so that editing this file never
re-triggers the warm-up and, through it, the case jobs):

    python workflow/scripts/warmup.py FLAG [--wake-method fast]

Uses ``panelsim.warmup()`` when it exists, else a tiny ``panelsim.simulate`` (N = N_step = 8,
one cycle). The test hook $PANELSIM_WORKFLOW_SIMULATOR (see _wf.py) replaces the simulator.
"""
import argparse
import logging
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _wf  # noqa: E402

p = argparse.ArgumentParser(description=__doc__)
p.add_argument("flag")
p.add_argument("--wake-method", default="fast")
args = p.parse_args()
log = _wf.setup_plain("warmup")

t0 = time.perf_counter()
simulate, source = _wf.simulator()
import panelsim  # noqa: E402

if source == "panelsim.simulate" and hasattr(panelsim, "warmup"):
    panelsim.warmup()
    log.info("panelsim.warmup() done")
else:
    from panelsim.study.case_table import swimmer_case
    numerics = {"N": 8, "N_step": 8, "max_cycles": 1, "u0": 0.1, "tolerance": 0.5,
                "wake_method": args.wake_method}
    simulate(swimmer_case({"Li": 0.4, "A_star": 0.5, "DC": 0.5, "f": 1.0}, numerics))
    log.info("tiny %s(N=8, N_step=8, max_cycles=1, wake_method=%s) done", source, args.wake_method)
dt = time.perf_counter() - t0
log.info("warm-up took %.1f s", dt)
Path(args.flag).parent.mkdir(parents=True, exist_ok=True)
Path(args.flag).write_text(f"numba warm-up done in {dt:.1f} s\n")
logging.shutdown()
