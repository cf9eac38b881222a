"""Snakemake script: the torsion-spring example study's figure (workflow/rules/torsion_spring.smk;
issue 22 example 1), from the gathered netCDF alone. Four panels against K* (log x): (a) mean
thrust T/(rho U^2 c), (b) mean actuator power P/(rho U^3 c), (c) efficiency eta = T U / P,
(d) the pitch's first-harmonic amplitude per heave amplitude and its phase lead over the heave;
panelsim's runs as points, Theodorsen's typical section as lines, the rigid foil (pure heave,
K* -> inf) dotted, and the efficiency peak of the runs marked."""
import sys

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821
import _wf  # noqa: E402

sm = snakemake  # noqa: F821
log = _wf.setup(sm, "fig_torsion_spring")
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import panelsim  # noqa: E402

ds = panelsim.io.read_dataset(sm.input[0])
K, Kc = ds.K_star.values, ds.K_star_curve.values
fig, axes = plt.subplots(2, 2, figsize=(9.0, 7.0), sharex=True, constrained_layout=True)
panels = [("thrust_coefficient_U", r"thrust $\overline{T}/(\rho U^2 c)$"),
          ("power_coefficient_U", r"actuator power $\overline{P}/(\rho U^3 c)$"),
          ("eta", r"efficiency $\eta = \overline{T}U/\overline{P}$")]
for ax, (name, label) in zip(axes.flat, panels):
    ax.plot(Kc, ds[f"{name}_curve"], "-", color="C0", label="typical section (Theodorsen)")
    ax.axhline(float(ds[f"{name}_rigid"]), color="0.5", ls=":", lw=1,
               label=r"rigid (pure heave, $K^*\to\infty$)")
    ax.plot(K, ds[name], "o", color="C3", label="panelsim")
    ax.set_ylabel(label)
    ax.grid(alpha=0.3)
ax = axes.flat[2]
Kp = float(ds.eta_peak_K_star)
ax.axvline(Kp, color="C3", ls="--", lw=0.8)
ax.text(0.03, 0.04, f"runs' largest: K* = {Kp:g}, " + r"$\eta$" + f" = {float(ds.eta_peak):.3f}",
        transform=ax.transAxes, fontsize=8, color="C3")
axes.flat[0].legend(fontsize=8, loc="best")
# (d) the pitch response: amplitude per heave amplitude, phase lead over the heave
ax = axes.flat[3]
ax.plot(Kc, ds.theta_amplitude_ratio_curve, "-", color="C0")
ax.plot(K, ds.theta_amplitude_ratio, "o", color="C3")
ax.set_ylabel(r"pitch amplitude $\theta_1/(h_0/c)$ (rad)")
ax.grid(alpha=0.3)
Kr = float(ds.resonance_K_star_theory)
for a in axes.flat:
    a.axvline(Kr, color="C0", ls="-.", lw=0.6)
ax.text(0.03, 0.96, f"resonance (theory, dash-dotted): K* = {Kr:.3g}", fontsize=8,
        color="C0", va="top", transform=ax.transAxes)
ph = ax.twinx()
ph.plot(Kc, ds.theta_phase_deg_curve, "--", color="C2")
ph.plot(K, ds.theta_phase_deg, "s", mfc="none", color="C2")
ph.set_ylabel("pitch leads heave by (deg), dashed / squares", color="C2")
ph.set_ylim(0, 180)
ph.set_yticks(np.arange(0, 181, 45))
for a in axes[1]:
    a.set_xlabel(r"torsional stiffness $K^* = K/(\rho U^2 c^2)$")
axes.flat[0].set_xscale("log")
fig.suptitle(f"heaving foil, leading-edge spring: k = {ds.attrs['study_k']:g}, "
             f"h0/c = {ds.attrs['study_heave']:g}, I* = {ds.attrs['study_I_star']:g}, "
             f"N = N_step = {ds.attrs['study_N']}, {ds.attrs['study_n_cycles']} cycles, "
             f"rollup {ds.attrs['study_rollup']}", fontsize=10)
fig.savefig(sm.output[0], dpi=int(sm.params.dpi))
log.info("%s", sm.output[0])
