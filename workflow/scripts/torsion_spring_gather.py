"""Snakemake script: the torsion-spring example study's table (workflow/rules/torsion_spring.smk;
issue 22 example 1). For every K* the last cycle of its run -- the realised pitch's first
harmonic relative to the heave, the realised A*, thrust, powers, efficiency, the coupling's
flow solves per step and how settled the run is -- beside Theodorsen's typical section at the
same K* (panelsim.theory.section_response, section_power: passive pitch driven by heave), and
the typical section's curves over a log grid of K* for the figure. One netCDF; every variable
has units and a long name.

Normalisations: C_T = T/(rho c f^2 A^2), C_P = P/(rho c f^2 A^2 U) with A = A* c the realised
peak-to-peak TE excursion (panelsim's, and the theory's with its own A*); since A* changes with
K*, also T/(rho U^2 c) and P/(rho U^3 c) (= C_T k^2 A*^2, C_P k^2 A*^2); eta = T U / P_actuator
(no damper here: P_actuator = the fluid power over a periodic cycle)."""
import math
import sys

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821
import _wf  # noqa: E402

sm = snakemake  # noqa: F821
log = _wf.setup(sm, "torsion_spring_gather")
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

import panelsim  # noqa: E402
from panelsim.runs.passive import first_harmonic  # noqa: E402
from panelsim.runs.recording import cycle_means  # noqa: E402
from panelsim.theory import section_power, section_response  # noqa: E402

s = dict(sm.params.study)
K_list = [float(K) for K in sm.params.K_star]
k, h0, pivot = float(s["k"]), float(s["heave"]), float(s["pivot"])
rho, U, c = float(s["rho"]), float(s["U"]), float(s["chord"])

# name: (units, long name); the theory's variables add " (typical section)"
VARIABLES = {
    "theta_amplitude_ratio": ("rad", "first-harmonic pitch amplitude over the heave amplitude, "
                                     "theta_1 / (h0 / c), last cycle"),
    "theta_phase_deg": ("degree", "phase by which the pitch's first harmonic leads the heave's "
                                  "(nose up, h up), last cycle"),
    "A_star": ("1", "realised peak-to-peak trailing-edge excursion / chord A*, last cycle"),
    "C_T": ("1", "mean thrust coefficient T / (rho c f^2 A^2), A = A* c realised"),
    "C_P": ("1", "mean actuator power coefficient P_actuator / (rho c f^2 A^2 U), A = A* c "
                 "realised (= the fluid power: no damper)"),
    "thrust_coefficient_U": ("1", "mean thrust over rho U^2 c: T / (rho U^2 c) = C_T k^2 A*^2"),
    "power_coefficient_U": ("1", "mean actuator power over rho U^3 c: P_actuator / (rho U^3 c) "
                                 "= C_P k^2 A*^2"),
    "eta": ("1", "propulsive efficiency T U / P_actuator"),
}
SIM_ONLY = {
    "power_fluid_coefficient_U": ("1", "mean power into the fluid over rho U^3 c (panelsim's "
                                       "power_mean; equals the actuator's over a periodic cycle)"),
    "coupling_iterations_mean": ("1", "mean flow solves per strongly coupled step"),
    "coupling_iterations_max": ("1", "most flow solves in one strongly coupled step"),
    "thrust_last_cycle_change": ("1", "|mean thrust of the last cycle / of the one before - 1|: "
                                      "how settled the run is"),
    "theta_amplitude_settled": ("1", "|first-harmonic pitch amplitude of the last cycle / of "
                                     "the one before - 1|"),
    "wall_time": ("s", "wall time of the run"),
}


def theory(K_star):
    """The typical section's numbers at K_star (inf: a rigid link, no pitch)."""
    r = section_response(k, pivot, K_star=K_star, I_star=float(s["I_star"]),
                         D_star=float(s["D_star"]), h0=h0)
    p = section_power(r)
    ratio = abs(r.theta) / h0
    return {"theta_amplitude_ratio": ratio,
            "theta_phase_deg": math.degrees(np.angle(r.theta / r.h)) if ratio > 0 else math.nan,
            "A_star": p.A_star, "C_T": p.C_T, "C_P": p.C_P_actuator,
            "thrust_coefficient_U": p.C_T * k ** 2 * p.A_star ** 2,
            "power_coefficient_U": p.C_P_actuator * k ** 2 * p.A_star ** 2,
            "eta": p.C_T / p.C_P_actuator}


def simulated(path):
    """The run's last-cycle numbers (panelsim's cycle means and first harmonics)."""
    ds = panelsim.io.read_dataset(path)
    f = float(ds.f)
    T = 1.0 / f
    t = ds.time.values
    n = int(s["n_cycles"])
    t1 = n * T

    def window(j):          # the j-th cycle from the end
        return t1 - j * T, t1 - (j - 1) * T

    th, hv = (first_harmonic(t, ds[v].values, *window(1)) for v in ("theta", "h"))
    if n >= 2:
        th_before = first_harmonic(t, ds.theta.values, *window(2))
        thrust_before = cycle_means({"time": t, "thrust": ds.thrust.values}, *window(2),
                                    ["thrust"])["thrust"]
    T_mean, P_act = float(ds.thrust_mean), float(ds.power_actuator_mean)
    A = float(ds.A_star_actual)
    q = rho * c * f ** 2 * (A * c) ** 2
    out = {"theta_amplitude_ratio": abs(th) / h0,
           "theta_phase_deg": math.degrees(np.angle(th / hv)),
           "A_star": A, "C_T": T_mean / q, "C_P": P_act / (q * U),
           "thrust_coefficient_U": T_mean / (rho * U ** 2 * c),
           "power_coefficient_U": P_act / (rho * U ** 3 * c),
           "eta": T_mean * U / P_act,
           "power_fluid_coefficient_U": float(ds.power_mean) / (rho * U ** 3 * c),
           "coupling_iterations_mean": float(ds.coupling_iterations_mean),
           "coupling_iterations_max": float(ds.coupling_iterations_max),
           "thrust_last_cycle_change": (abs(T_mean / thrust_before - 1.0) if n >= 2
                                        else math.nan),
           "theta_amplitude_settled": abs(abs(th) / abs(th_before) - 1.0) if n >= 2 else math.nan,
           "wall_time": float(ds.attrs.get("wall_time", math.nan))}
    # panelsim's own C_T (normalised by its realised A*) is the same number
    if not math.isclose(out["C_T"], float(ds.C_T), rel_tol=1e-6, abs_tol=1e-9):
        log.warning("%s: C_T %.6g here, %.6g in the run", path, out["C_T"], float(ds.C_T))
    K_run = float(ds.K_star)
    return K_run, out


rows, K_runs = [], []
for K_star, path in zip(K_list, sm.input):
    K_run, row = simulated(path)
    if not math.isclose(K_run, K_star, rel_tol=1e-9):
        raise SystemExit(f"{path}: K*={K_run} in the run, {K_star} in the study")
    K_runs.append(K_run)
    rows.append(row)
    log.info("K* = %g: %s", K_star, ", ".join(f"{n} {v:.4g}" for n, v in row.items()))

order = np.argsort(K_list)
K_sorted = np.asarray(K_list)[order]
lo, hi = min(K_list), max(K_list)
grid = np.geomspace(lo / 4.0, hi * 4.0, int(s["theory_points"]))
curve = [theory(K) for K in grid]
at_K = [theory(K) for K in K_sorted]
rigid = theory(math.inf)

data = {}
for name, (units, long_name) in {**VARIABLES, **SIM_ONLY}.items():
    data[name] = xr.DataArray(np.array([rows[i][name] for i in order]), dims="K_star",
                              attrs={"units": units, "long_name": long_name + " (panelsim)"})
for name, (units, long_name) in VARIABLES.items():
    data[f"{name}_theory"] = xr.DataArray(
        np.array([r[name] for r in at_K]), dims="K_star",
        attrs={"units": units, "long_name": long_name + " (Theodorsen's typical section)"})
    data[f"{name}_curve"] = xr.DataArray(
        np.array([r[name] for r in curve]), dims="K_star_curve",
        attrs={"units": units, "long_name": long_name + " (Theodorsen's typical section, "
                                                        "curve over K*)"})
    data[f"{name}_rigid"] = xr.DataArray(
        rigid[name], attrs={"units": units, "long_name": long_name + " (typical section, rigid "
                                                                     "link K* = inf: pure heave)"})

eta_sim = data["eta"].values
eta_curve = data["eta_curve"].values
i_sim, i_curve = int(np.nanargmax(eta_sim)), int(np.nanargmax(eta_curve))
res = data["theta_amplitude_ratio_curve"].values
peaks = {
    "eta_peak_K_star": (K_sorted[i_sim], "K* of the largest efficiency among the runs (panelsim)"),
    "eta_peak": (eta_sim[i_sim], "largest efficiency among the runs (panelsim)"),
    "eta_peak_K_star_theory": (grid[i_curve], "K* of the largest efficiency on the typical "
                                              "section's curve (at an end of the curve: no "
                                              "interior maximum)"),
    "thrust_peak_K_star": (K_sorted[int(np.nanargmax(data["thrust_coefficient_U"].values))],
                           "K* of the largest thrust T / (rho U^2 c) among the runs (panelsim)"),
    "thrust_peak_K_star_theory": (grid[int(np.nanargmax(data["thrust_coefficient_U_curve"]
                                                        .values))],
                                  "K* of the largest thrust T / (rho U^2 c) on the typical "
                                  "section's curve"),
    "resonance_K_star_theory": (grid[int(np.nanargmax(res))],
                                "K* of the largest pitch amplitude on the typical section's "
                                "curve (the resonance)"),
}
for name, (value, long_name) in peaks.items():
    data[name] = xr.DataArray(float(value), attrs={"units": "1", "long_name": long_name})

ds = xr.Dataset(data, coords={
    "K_star": ("K_star", K_sorted, {"units": "1", "long_name": "torsional stiffness "
                                    "K* = K / (rho U^2 c^2) of the leading-edge spring"}),
    "K_star_curve": ("K_star_curve", grid, {"units": "1", "long_name": "torsional stiffness K* "
                                            "of the typical section's curves"})})
ds.attrs.update({
    "title": "panelsim torsion-spring study: a heaving foil with a leading-edge spring over K*",
    "source": f"panelsim {panelsim.__version__}",
    "Conventions": "CF-1.8",
    "references": "issue 22 example 1; Theodorsen (1935) NACA 496; Garrick (1936) NACA 567",
    "description": ("towed foil heaving h = h0 c sin(2 pi f t) at its pivot, pitching only "
                    "through a torsional spring there whose base is not pitched; last-cycle "
                    "numbers of each run beside Theodorsen's typical section"),
    **{f"study_{key}": (str(v) if isinstance(v, bool) else v) for key, v in s.items()
       if key in ("k", "heave", "pivot", "section", "thickness", "I_star", "D_star", "U",
                  "chord", "rho", "rollup", "N", "N_step", "n_cycles")},
})
panelsim.io.write_dataset(ds, sm.output[0])
log.info("eta peaks at K* = %g among the runs (%.4f); theory's curve: K* = %.3g; thrust peak "
         "K* = %g (theory %.3g); resonance (theory) K* = %.3g", K_sorted[i_sim], eta_sim[i_sim],
         grid[i_curve], float(ds.thrust_peak_K_star), float(ds.thrust_peak_K_star_theory),
         float(ds.resonance_K_star_theory))
