"""Snakemake script: one case of the school example study (workflow/rules/school.smk;
docs/method.md §7) -- a leader and a free follower in tandem, or (params.lone) the swimmer
alone. Writes a JSON summary, and the school's netCDF beside it. A follower that runs into the
leader is a result (status 'collided', with the records of the full cycles before the contact),
not a failure; a diverged run is recorded as 'diverged'."""
import json
import os
import sys
import time

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821
import _wf  # noqa: E402

sm = snakemake  # noqa: F821
log = _wf.setup(sm, "school_case")
import panelsim  # noqa: E402
from panelsim.school.multibody import OverlapError  # noqa: E402


def summary(ds):
    """Means of the run's last cycle(s) and the follower's gap after every cycle (chords, LE to
    LE); for a collided run, of its last full cycle before the contact."""
    return dict(n_cycles=int(ds.n_cycles), CoT_leader=float(ds.CoT[0]),
                CoT_follower=float(ds.CoT[1]), U_leader=float(ds.U_mean[0]),
                U_follower=float(ds.U_mean[1]), CoT_group=float(ds.CoT_group),
                gap_history=[float(g) for g in ds.gap_cycle.values[1]])


s = dict(sm.params.study)
DC, lag = float(sm.params.DC), float(sm.params.lag)
case = panelsim.SwimmerCase(Li=s["Li"], A_star=s["A_star"], DC=DC, f=s["f"], N=s["N"],
                            N_step=s["N_step"], max_cycles=s["max_cycles"], u0="scaling",
                            # the plain path this study ran on (no longer the defaults)
                            acceleration="none", merge_spacing=0.0, tree_near_cutoff=12.0)
t0 = time.perf_counter()
row = {"DC": DC, "lag_deg": lag}
nc = os.path.splitext(sm.output[0])[0] + ".nc"
if sm.params.lone:
    ds = panelsim.simulate(case, progress=lambda j, U, ct: log.info("cycle %d U=%.6f C_T,net=%+.3e",
                                                                      j, U, ct))
    row.update(status="converged" if int(ds.converged) else "cycle limit", CoT=float(ds.CoT),
               U_mean=float(ds.U_mean), n_cycles=int(ds.n_cycles))
else:
    school = panelsim.SchoolCase(
        bodies=[case, panelsim.SchoolMember(case, x0=1.0 + s["initial_gap"], phase_deg=lag)],
        gap_tolerance=s["gap_tolerance"], max_cycles=s["max_cycles"])
    try:
        ds = panelsim.simulate_school(
            school, progress=lambda j, k, U, ct: log.info("cycle %d body %d U=%.6f C_T,net=%+.3e",
                                                          j, k, U, ct))
    except OverlapError as exc:
        log.info("%s", exc)
        row.update(status="collided", message=str(exc), collision_cycle=exc.time * case.f * case.DC)  # t / T_cycle
        if exc.partial is not None:     # the full cycles before the contact
            panelsim.io.write_dataset(exc.partial, nc)
            row.update(summary(exc.partial))
    except panelsim.SolverDivergenceError as exc:
        log.error("%s", exc)
        row.update(status="diverged", message=str(exc))
    else:
        panelsim.io.write_dataset(ds, nc)
        row.update(status="converged" if int(ds.converged) else "cycle limit",
                   gap=float(ds.gap[1]), **summary(ds))
row["wall_time"] = time.perf_counter() - t0
tmp = sm.output[0] + ".tmp"
with open(tmp, "w") as fh:
    json.dump(row, fh, indent=1)
os.replace(tmp, sm.output[0])
log.info("%s: %s in %.1f s", sm.output[0], row["status"], row["wall_time"])
