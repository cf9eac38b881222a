# Torsion-spring example study (issue 22 example 1): a heaving foil with a leading-edge spring,
# over stiffness. A thin teardrop (b/c = 0.02) towed at k = 1 heaves at its leading edge,
# h = 0.1 c sin(2 pi f t); it pitches only through a massless torsional spring there whose base
# is not pitched (pitch_deg = 0: passive pitch driven by heave). One job per K* =
# K/(rho U^2 c^2), gathered beside Theodorsen's typical section into
# results/torsion_spring/torsion_spring.nc, one figure in figures/torsion_spring/.
#
#   snakemake -j2 --configfile studies/torsion_spring.yaml
#   snakemake -j2 --configfile studies/torsion_spring.yaml \
#       --config torsion_spring='{K_star: [2, 8], N: 24, N_step: 24, n_cycles: 2}'   (a small one)
# Checked against panelsim/data/torsion_spring.schema.yaml before any job.
study: torsion_spring
torsion_spring:
  results_dir: results/torsion_spring
  figures_dir: figures/torsion_spring
  dpi: 200
  k: 1.0                    # f c / U
  heave: 0.1                # h0 / c, at the pivot
  pivot: 0.0                # the spring (and the heave) at the leading edge
  section: teardrop
  thickness: 0.02
  I_star: 0.0               # massless foil: I / (rho c^4)
  D_star: 0.0               # no structural damping
  K_star: [0.5, 1, 2, 3, 5, 8, 12, 20, 50]
  U: 0.1                    # m/s (with chord 0.07 m: f = 1.43 Hz)
  chord: 0.07
  rho: 1000.0
  rollup: false             # the wake convects with the free stream (the linear theory's wake)
  N: 80
  N_step: 80
  n_cycles: 6
  theory_points: 400
