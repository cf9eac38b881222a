# An example study beyond the seed (docs/method.md §3): combined heave and pitch of the seed's
# teardrop (b/c = 0.1) about its leading edge, self-propelled at Li = 0.08, f = 1 Hz.
#   h(t) = h0 c sin(2 pi f t),  theta(t) = theta0 sin(2 pi f t + phase)   (pitch leads heave)
# theta0 is solved for so that the peak-to-peak trailing-edge excursion is A* = 0.5 (A_star is the
# target when heave > 0 and pitch_deg is not given); continuous (DC = 1) and intermittent
# (DC = 0.5, the seed's tanh burst envelope, envelope_power 1). 3 x 2 x 2 = 12 cases.
#
#   snakemake -j2 --configfile studies/heave_pitch.yaml      -> results/heave_pitch/
#
# `study: generic`: this file replaces config.yaml (it is not merged over the seed's sweep), and
# only the cases, sweep.nc and the figure below are made (no scaling fits, no normalisation, none
# of the seed's figures).
study: generic
results_dir: results/heave_pitch

numerics:                # the seed's (config.yaml)
  N: 150
  N_step: 150
  tolerance: 1.0e-4
  max_cycles: 400
  steady_cycles: 2
  min_cycles: 3
  u0: scaling
  wake_method: fast
  delta: 0.06
  te_panel_factor: 0.4
  # this study ran on the plain path (before these were the defaults); kept so that its cases,
  # case hashes and committed results stay what they are
  acceleration: none
  merge_spacing: 0.0
  tree_near_cutoff: 12.0

sweeps:
  heave_pitch:
    Li: [0.08]
    f: [1.0]
    A_star: [0.5]
    DC: [1.0, 0.5]
    heave: [0.1, 0.2]
    phase_deg: [60, 90, 120]

generic_figures:
  output_dir: results/heave_pitch/figures
  dpi: 200
  cot_vs_speed:          # CoT against U_mean: a line per phase, markers by h0, line styles by DC
    line: phase_deg
    marker: heave
    linestyle: DC
    title: "heave + pitch, Li = 0.08, A* = 0.5, f = 1 Hz"
