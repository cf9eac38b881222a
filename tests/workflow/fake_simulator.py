"""A fast synthetic stand-in for panelsim.simulate, used by workflow tests (never by the study).

Results follow the scaling laws exactly with the coefficients below (so fits can be checked),
in the per-case netCDF layout of panelsim.io (docs/method.md §8.2). Environment hooks:
  PANELSIM_FAKE_FAIL=<case id>[,<case id>]         raise SolverDivergenceError for those cases
  PANELSIM_FAKE_UNCONVERGED=<case id>[,...]         return converged = 0, status_code = 1
  PANELSIM_FAKE_CRASH=<case id>[,...]               raise RuntimeError (a bug: the job must fail)
  PANELSIM_FAKE_SLEEP=<seconds>                      sleep first (a run long enough to be killed)
"""
import json
import os
import sys
import time
from pathlib import Path

import numpy as np
import xarray as xr

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from panelsim.study import scaling  # noqa: E402
from panelsim.errors import SolverDivergenceError  # noqa: E402
from panelsim.study.case_table import case_id  # noqa: E402
from panelsim.io import annotate  # noqa: E402

FAKE = {"c1": 2.0, "c2": 2.5, "c3": 4.0, "c4": 15.0, "c5": 20.0}


def simulate(case, progress=False):
    cid = case_id(case.Li, case.f, case.DC, case.A_star, case.N, case.N_step)
    time.sleep(float(os.environ.get("PANELSIM_FAKE_SLEEP", "0")))
    if cid in os.environ.get("PANELSIM_FAKE_FAIL", "").split(","):
        raise SolverDivergenceError(f"synthetic divergence of {cid}")
    if cid in os.environ.get("PANELSIM_FAKE_CRASH", "").split(","):
        raise RuntimeError(f"synthetic crash of {cid}")
    unconv = cid in os.environ.get("PANELSIM_FAKE_UNCONVERGED", "").split(",")
    k = scaling.predict_k(case.Li, case.DC, case.A_star, FAKE["c1"], FAKE["c2"])
    # a small resolution-dependent perturbation, so the discretisation cases differ
    k *= 1.0 + 0.5 / case.N + 0.3 / case.N_step
    U = case.f * case.chord / k
    St = case.A_star * k
    CTb = float(scaling.ct_cont(k, FAKE["c1"], FAKE["c2"]))
    CPb = float(scaling.cp_cont(k, St, FAKE["c3"], FAKE["c4"], FAKE["c5"]))
    A = case.A_star * case.chord
    m = case.mass()
    P = CPb * case.DC * case.rho * case.chord * case.f ** 2 * A ** 2 * U
    scal = {"U_mean": U, "St": St, "k": k, "C_T": CTb * case.DC, "C_P": CPb * case.DC,
            "C_T_burst": CTb, "C_P_burst": CPb, "eta": CTb / CPb, "CoT": P / (m * U),
            "C_T_net": 3e-3 if unconv else 1e-5}
    t = np.linspace(0.0, 1.0, 11)
    ds = xr.Dataset(
        {"theta": ("time", np.sin(2 * np.pi * t)), "U": ("time", np.full(t.size, U)),
         "x_le": ("time", U * t), "thrust": ("time", np.ones(t.size)), "drag": ("time", np.ones(t.size)),
         "power": ("time", np.ones(t.size)), "lift": ("time", np.zeros(t.size)),
         "U_cycle": ("cycle", [U, U]), "C_T_net_cycle": ("cycle", [1e-3, scal["C_T_net"]])},
        coords={"time": ("time", t, {"units": "s"}), "cycle": ("cycle", [1, 2])})
    for name, v in scal.items():
        ds[name] = ((), float(v), {"units": "1", "long_name": name})
    ds["converged"] = ((), np.int8(0 if unconv else 1))
    ds["n_cycles"] = ((), np.int32(2))
    ds["status_code"] = ((), np.int8(1 if unconv else 0))
    for name in ("Li", "A_star", "DC", "f", "N", "N_step", "m_star", "S_wp", "chord", "rho"):
        ds.coords[name] = getattr(case, name)
    for name, v in case.as_dict().items():
        ds.attrs[name] = str(v) if isinstance(v, (bool, str)) else v
    ds.attrs["case_json"] = json.dumps(case.as_dict())
    ds.attrs["wall_time"] = 0.01
    ds.attrs["source"] = "fake simulator (tests/workflow)"
    return annotate(ds)   # like panelsim.io.build_dataset
