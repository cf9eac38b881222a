"""Snakemake script: one stiffness of the torsion-spring example study
(workflow/rules/torsion_spring.smk; issue 22 example 1). A foil towed at U heaves at its leading
edge, h = h0 c sin(2 pi f t), and pitches only through a torsional spring there whose base is
not pitched (panelsim.study.config.torsion_spring_case). Writes the run's netCDF (panelsim's own
variables, with units and long names). A body that diverges fails the job (the error names the
parameters)."""
import sys
import time

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821
import _wf  # noqa: E402

sm = snakemake  # noqa: F821
log = _wf.setup(sm, "torsion_spring_case")
import panelsim  # noqa: E402
from panelsim.study.config import torsion_spring_case  # noqa: E402

K_star = float(sm.params.K_star)
case = torsion_spring_case(dict(sm.params.study), K_star)
log.info("K* = %g: %r", K_star, case)
t0 = time.perf_counter()
ds = panelsim.simulate_prescribed(case)
panelsim.io.write_dataset(ds, sm.output[0])
log.info("K* = %g: theta amplitude %.4f rad, A* %.4f, C_T %.4f, C_P %.4f, eta %.4f, "
         "%.2f flow solves per step (max %d), %.1f s", K_star, float(ds.theta_amplitude),
         float(ds.A_star_actual), float(ds.C_T), float(ds.C_P), float(ds.eta),
         float(ds.coupling_iterations_mean), int(ds.coupling_iterations_max),
         time.perf_counter() - t0)
