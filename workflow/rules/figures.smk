# The seed's figures from the netCDF results -> {figures.output_dir}/<label>.png and .pdf.
#
#   snakemake -j2 figures                         full study -> figures/
#   snakemake -j2 figures --config preset=quick   low resolution -> results/quick/figures/
#
# Inputs, all netCDF: the gathered results (sweep.nc, scaling.nc, normalised.nc), per-case time
# series (the sweep's case files when the case is in the sweep with the same numerics, else a
# dedicated run in {RESULTS}/figure_runs/), and wake-snapshot runs in {RESULTS}/flow/ for the
# flow-field figures. The continuous counterpart of fig. average_jet is found by the checkpoint
# match_frequency (log-log interpolation of the gathered continuous f-sweep to the mean speed of the
# DC = figures.flow.generic_DC swimmer); its chosen frequency is read by an input function.
# Plotting scripts never simulate: every run is its own job here.
import json

FIG = config["figures"]
FIG_DIR = FIG["output_dir"].rstrip("/")
FIG_DPI = int(FIG["dpi"])
FIG_LABELS = ["velocity", "performance", "generic_flow_field", "DC_similarity", "average_jet",
              "Ct_Cp_unscaled", "thrust_over_cycle", "Ct_and_Cp", "Scaling_vs_simulation",
              "mechanism", "DiscInd"]
FIG_LOGS = f"{RESULTS}/logs/figures"


def fig_outputs(label):
    """<label>.png (in the Snakemake report, captioned from figures/README.md) and <label>.pdf."""
    return [report(f"{FIG_DIR}/{label}.png", caption=f"../report/figures/{label}.rst",
                   category="Figures", labels={"figure": label}),
            f"{FIG_DIR}/{label}.pdf"]


FIGURE_FILES = [f"{FIG_DIR}/{label}.{ext}" for label in FIG_LABELS for ext in ("png", "pdf")]


def figure_targets(wildcards=None):
    """Figures requested by `rule all`: the full study, and any preset with a `figures` section
    of its own (e.g. quick). A preset without one (such as the tests' synthetic presets, whose
    fake results have no time series) builds no figures unless `figures` is asked for."""
    name = config.get("preset", "full")
    if name in (None, "", "full") or "figures" in (config.get("presets", {}).get(name) or {}):
        return FIGURE_FILES
    return []


# ---- dedicated runs: numerics per tag -------------------------------------------------------
def _with(numerics, over):
    out = dict(numerics)
    out.update({k: v for k, v in (over or {}).items() if v is not None})
    return out


RUN_NUMERICS = {
    "base": dict(NUMERICS),
    # U(t) from the seed's start: the plain coupling, never speed restarts (docs/method.md §6.1)
    "velocity": _with(NUMERICS, {"u0": FIG["velocity"].get("u0"), "acceleration": "none"}),
}
FLOW = FIG["flow"]
FLOW_NUMERICS = _with(NUMERICS, FLOW.get("numerics"))


def _uniq(values, nd=9):
    return sorted({round(float(v), nd) for v in values})


# snapshot times t/T_cycle of every flow run: the uniform set for the time average, the seed's
# times of fig. generic_flow_field, and the burst phase of fig. DC_similarity for each DC
FLOW_FRACTIONS = _uniq(
    [k / FLOW["n_mean_snapshots"] for k in range(1, FLOW["n_mean_snapshots"] + 1)]
    + list(FLOW["generic_times"])
    + [min(1.0, FLOW["similarity_phase"] * d) for d in FLOW["DC"]])


def figure_case(tag, Li, A_star, DC, f, N=None, N_step=None):
    """Per-case file of a time-series figure: the sweep's own file when the case is in the sweep
    and run with the sweep's numerics, else a dedicated run {RESULTS}/figure_runs/<tag>/<id>.nc."""
    num = RUN_NUMERICS[tag]
    N = int(N if N is not None else num["N"])
    N_step = int(N_step if N_step is not None else num["N_step"])
    cid = _cases.case_id(Li, f, DC, A_star, N, N_step)
    if cid in CASES and num == NUMERICS:
        return case_file(cid)
    return f"{RESULTS}/figure_runs/{tag}/{cid}.nc"


def flow_file(DC, f=None):
    n = FLOW_NUMERICS
    cid = _cases.case_id(FLOW["Li"], FLOW["f"] if f is None else f, DC, FLOW["A_star"],
                         int(n["N"]), int(n["N_step"]))
    return f"{RESULTS}/flow/{cid}.nc"


def _run_params(wildcards):
    p = _cases.parse_case_id(wildcards.case)
    return {k: p[k] for k in ("Li", "A_star", "DC", "f", "N", "N_step")}


VELOCITY_RUNS = [figure_case("velocity", FIG["velocity"]["Li"], FIG["velocity"]["A_star"], d,
                             FIG["velocity"]["f"]) for d in FIG["velocity"]["DC"]]
THRUST_RUNS = [figure_case("base", FIG["thrust_over_cycle"]["Li"],
                           FIG["thrust_over_cycle"]["A_star"], d, FIG["thrust_over_cycle"]["f"])
               for d in FIG["thrust_over_cycle"]["DC"]]
_D = FIG["discretisation"]
DISC_RUNS = list(dict.fromkeys(
    [figure_case("base", _D["Li"], _D["A_star"], _D["DC"], _D["f"], N=n, N_step=NUMERICS["N_step"])
     for n in _D["N"]]
    + [figure_case("base", _D["Li"], _D["A_star"], _D["DC"], _D["f"], N=NUMERICS["N"], N_step=s)
       for s in _D["N_step"]]))
FLOW_RUNS = {float(d): flow_file(d) for d in FLOW["DC"]}
GENERIC_FLOW = flow_file(FLOW["generic_DC"])
MATCHED_JSON = f"{RESULTS}/flow/matched_continuous.json"

wildcard_constraints:
    tag="|".join(RUN_NUMERICS),


# ---- runs -----------------------------------------------------------------------------------
rule figure_run:
    """A swimmer case a time-series figure needs that the sweep does not hold (another start
    speed, or a resolution of the discretisation figure): panelsim.simulate, like rule simulate."""
    input:
        warmup=ancient(WARMUP_FLAG),
    output:
        f"{RESULTS}/figure_runs/{{tag}}/{{case}}.nc",
    log:
        f"{RESULTS}/logs/figure_runs/{{tag}}/{{case}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/figure_runs/{{tag}}/{{case}}.tsv"
    params:
        case=_run_params,
        numerics=lambda w: RUN_NUMERICS[w.tag],
        snapshots=[],
    threads: 1
    resources:
        mem_mb=2000,
        runtime=720,
    script:
        "../scripts/fig_run_case.py"


rule flow_run:
    """A swimmer case run to steady state and then one more cycle with wake snapshots at
    FLOW_FRACTIONS of it (t/T_cycle), for the flow-field figures."""
    input:
        warmup=ancient(WARMUP_FLAG),
    output:
        f"{RESULTS}/flow/{{case}}.nc",
    log:
        f"{RESULTS}/logs/flow/{{case}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/flow/{{case}}.tsv"
    params:
        case=_run_params,
        numerics=FLOW_NUMERICS,
        snapshots=FLOW_FRACTIONS,
        n_mean_snapshots=FLOW["n_mean_snapshots"],
    threads: 1
    resources:
        mem_mb=4000,
        runtime=720,
    script:
        "../scripts/fig_run_case.py"


checkpoint match_frequency:
    """The frequency at which the continuous swimmer (same Li, A*) swims as fast as the
    DC = generic_DC swimmer: log-log interpolation of the gathered continuous f-sweep, rounded to
    the case-id precision (0.01 Hz). Its output (JSON) decides which flow run fig. average_jet needs."""
    input:
        sweep=SWEEP,
        intermittent=GENERIC_FLOW,
    output:
        MATCHED_JSON,
    log:
        f"{FIG_LOGS}/match_frequency.log",
    params:
        Li=FLOW["Li"],
        A_star=FLOW["A_star"],
        N=int(FLOW_NUMERICS["N"]),
        N_step=int(FLOW_NUMERICS["N_step"]),
    threads: 1
    script:
        "../scripts/fig_match_frequency.py"


def matched_flow_file(wildcards):
    with open(checkpoints.match_frequency.get().output[0]) as fh:
        return flow_file(1.0, f=json.load(fh)["f"])


# ---- figures --------------------------------------------------------------------------------
rule fig_velocity:
    input:
        runs=VELOCITY_RUNS,
    output:
        fig_outputs("velocity"),
    log:
        f"{FIG_LOGS}/velocity.log",
    params:
        figure=FIG["velocity"],
        dpi=FIG_DPI,
    threads: 1
    script:
        "../scripts/fig_velocity.py"


rule fig_thrust_over_cycle:
    input:
        runs=THRUST_RUNS,
    output:
        fig_outputs("thrust_over_cycle"),
    log:
        f"{FIG_LOGS}/thrust_over_cycle.log",
    params:
        figure=FIG["thrust_over_cycle"],
        dpi=FIG_DPI,
    threads: 1
    script:
        "../scripts/fig_thrust_over_cycle.py"


rule fig_DiscInd:
    input:
        runs=DISC_RUNS,
    output:
        fig_outputs("DiscInd"),
    log:
        f"{FIG_LOGS}/DiscInd.log",
    params:
        figure=FIG["discretisation"],
        N_ref=int(NUMERICS["N"]),
        N_step_ref=int(NUMERICS["N_step"]),
        dpi=FIG_DPI,
    threads: 1
    script:
        "../scripts/fig_DiscInd.py"


rule fig_sweep:
    """The figures made from the gathered results alone."""
    input:
        sweep=SWEEP,
        scaling=SCALING,
        normalised=NORMALISED,
    output:
        performance=fig_outputs("performance"),
        Ct_Cp_unscaled=fig_outputs("Ct_Cp_unscaled"),
        Ct_and_Cp=fig_outputs("Ct_and_Cp"),
        Scaling_vs_simulation=fig_outputs("Scaling_vs_simulation"),
        mechanism=fig_outputs("mechanism"),
    log:
        f"{FIG_LOGS}/sweep_figures.log",
    params:
        performance=FIG["performance"],
        mechanism=FIG["mechanism"],
        dpi=FIG_DPI,
    threads: 1
    script:
        "../scripts/fig_sweep.py"


rule fig_flow_fields:
    """generic_flow_field and DC_similarity: vorticity of the Krasny blobs on a grid."""
    input:
        generic=GENERIC_FLOW,
        runs=list(FLOW_RUNS.values()),
    output:
        generic_flow_field=fig_outputs("generic_flow_field"),
        DC_similarity=fig_outputs("DC_similarity"),
    log:
        f"{FIG_LOGS}/flow_fields.log",
    params:
        flow=FLOW,
        DCs=list(FLOW_RUNS),
        dpi=FIG_DPI,
    threads: 1
    resources:
        mem_mb=4000,
    script:
        "../scripts/fig_flow_fields.py"


rule fig_average_jet:
    """Continuous swimmer at the matched frequency vs the DC = generic_DC swimmer: vorticity and
    time-averaged streamwise velocity."""
    input:
        continuous=matched_flow_file,
        intermittent=GENERIC_FLOW,
        match=MATCHED_JSON,
    output:
        fig_outputs("average_jet"),
    log:
        f"{FIG_LOGS}/average_jet.log",
    params:
        flow=FLOW,
        dpi=FIG_DPI,
    threads: 1
    resources:
        mem_mb=4000,
    script:
        "../scripts/fig_average_jet.py"


rule figures:
    input:
        FIGURE_FILES,


localrules:
    fig_velocity,
    fig_thrust_over_cycle,
    fig_DiscInd,
    fig_sweep,
    match_frequency,
