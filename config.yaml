# The reproduction study of Akoz & Moored (2018), seed table tab:parameters.
# Validated against panelsim/data/config.schema.yaml and panelsim.params.RANGES before any job
# (panelsim.config). Numerics may be overridden on the command line, e.g.
#   snakemake -j2 --config preset=quick numerics='{N: 40, N_step: 40}'
#   snakemake -j2                         the full study -> results/
#   snakemake -j2 --config preset=quick   a small sweep at low resolution -> results/quick/
# Cases of a block: product of its lists; the study: union of the blocks, deduplicated by case id.

preset: full
results_dir: results

numerics:
  N: 150                 # body panels (seed); also the reference resolution used by the fits
  N_step: 150            # time steps per burst period (seed)
  tolerance: 1.0e-4      # steady state when |C_T,net| < tolerance over a cycle (seed)
  max_cycles: 400        # cycle limit; reaching it records the case with converged = 0
  steady_cycles: 2       # consecutive cycles that must meet the tolerance (means over them)
  min_cycles: 3          # no steady state declared before this many cycles
  u0: scaling            # start policy: initial speed in m/s (seed: 0.1) or "scaling" (Garrick
                         # estimate of the final speed; the steady state does not depend on it)
  wake_method: fast      # treecode rollup with a frozen far wake; the freeze distance is
                         # panelsim.params.Numerics' (docs/method.md §4.7)
  delta: 0.06            # Krasny core size / chord (seed)
  te_panel_factor: 0.4   # trailing-edge panel length / (|U| dt) (seed)
  # faster steady state and bounded cost for dense wakes (docs/method.md §6.1, §4.6):
  acceleration: newton   # speed restarts at the force-balance estimate (plain path: none)
  merge_spacing: 1.0     # merge same-sign wake vortex runs shorter than 1 delta, > 1 c behind
  tree_near_cutoff: 6.0  # exact Krasny kernel within 6 delta of a wake target (multipole beyond)

sweeps:
  continuous:            # 3 x 5 x 5 = 75 cases
    Li: [0.04, 0.08, 0.4]
    f: [0.2, 0.4, 0.6, 0.8, 1.0]
    A_star: [0.3, 0.4, 0.5, 0.6, 0.7]
    DC: [1.0]
  intermittent:          # 3 x 8 x 5 = 120 cases
    Li: [0.04, 0.08, 0.4]
    f: [1.0]
    A_star: [0.3, 0.4, 0.5, 0.6, 0.7]
    DC: [0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
  # Discretisation study (seed fig. DiscInd): N and N_step halved and doubled around 150.
  # N must be even for the panelling, so "half of 150" is N = 76. The N = 150, N_step = 150
  # case is also an intermittent case and runs once.
  discretisation_N:
    Li: [0.08]
    A_star: [0.5]
    DC: [0.5]
    f: [1.0]
    N: [76, 150, 300]
    N_step: [150]
  discretisation_N_step:
    Li: [0.08]
    A_star: [0.5]
    DC: [0.5]
    f: [1.0]
    N: [150]
    N_step: [75, 150, 300]

# Figures of the seed (workflow/rules/figures.smk; `snakemake -j2 figures`). Each figure is made
# from the netCDF results alone. Time-series figures use the sweep's case files when the case is
# in the sweep with the same numerics, else a dedicated run (<results_dir>/figure_runs/); the
# flow-field figures use wake-snapshot runs (<results_dir>/flow/). Sweep-based figures pick the
# nearest available Li / A* / DC when the seed's value is absent and say so on the figure.
figures:
  output_dir: figures    # <label>.png and <label>.pdf
  dpi: 300
  velocity:              # seed fig. velocity: start from U0 = 0.1 m/s as the seed does
    Li: 0.04
    A_star: 0.7
    f: 1.0
    DC: [1.0, 0.5]
    u0: 0.1
  thrust_over_cycle:
    Li: 0.04
    A_star: 0.7
    f: 1.0
    DC: [0.6, 0.8, 1.0]
  performance:           # panel (a); panels (b-d) show every Li of the sweep
    Li: 0.4
    A_star: 0.7
  mechanism:             # (a, b, e, f) at Li, A*; (c, d) mark the two highlighted swimmers
    Li: 0.08
    A_star: 0.7
    highlight:
      - {Li: 0.04, A_star: 0.7}
      - {Li: 0.4, A_star: 0.3}
    highlight_DC: [1.0, 0.2]
  discretisation:        # seed fig. DiscInd (the sweep's discretisation study)
    Li: 0.08
    A_star: 0.5
    DC: 0.5
    f: 1.0
    N: [76, 150, 300]
    N_step: [75, 150, 300]
  flow:                  # wake snapshots after steady state; Li, A*, f of the intermittent runs
    Li: 0.08
    A_star: 0.7
    f: 1.0
    DC: [0.2, 0.4, 0.6, 0.8]
    generic_DC: 0.2                       # fig. generic_flow_field and the average_jet pair
    generic_times: [0.05, 0.2, 0.6, 1.0]  # t / T_cycle
    similarity_phase: 1.0                 # fig. DC_similarity at t / T_burst (end of the burst)
    n_mean_snapshots: 40                  # uniform in t / T_cycle, for the time-averaged field
    grid_spacing: 0.025                   # chords
    vorticity_window: [-1.0, 22.0, -2.5, 2.5]   # x/c (from the leading edge), z/c
    mean_window: [-1.0, 12.0, -2.0, 2.0]
    numerics: {}                          # overrides of `numerics` for the snapshot runs

presets:
  quick:
    description: >
      Reduced sweep at low resolution, end to end in a few minutes on 2 cores (CI). Two
      continuous frequencies per (Li, A*) so that the intermittent cases can be normalised.
    results_dir: results/quick
    numerics:
      N: 48
      N_step: 48
      tolerance: 2.0e-4
      max_cycles: 150
      u0: scaling     # start near the final speed (Garrick estimate): fewer cycles
    sweeps:
      quick_continuous:
        Li: [0.08, 0.4]
        A_star: [0.5, 0.7]
        f: [0.6, 1.0]
        DC: [1.0]
      quick_intermittent:
        Li: [0.08, 0.4]
        A_star: [0.5, 0.7]
        f: [1.0]
        DC: [0.5, 0.7]
    # Every figure at low resolution (CI), from the runs above and the preset's numerics; what
    # is not listed here takes the schema defaults (the seed's selections, as in `figures` above).
    # Sweep-based figures then use the nearest Li / A* / DC this sweep has and say so.
    figures:
      output_dir: results/quick/figures
      dpi: 150
      discretisation:    # no discretisation block in this sweep: dedicated runs around N = 48
        Li: 0.08
        A_star: 0.5
        DC: 0.5
        f: 1.0
        N: [24, 48, 96]
        N_step: [24, 48, 96]
      flow:              # the rest of flow (cases, times, windows) as in the schema defaults
        n_mean_snapshots: 20
        grid_spacing: 0.05
