# The school example study (studies/school.yaml; docs/method.md §7), included by the Snakefile
# when the config has a `school` block:
#   snakemake -j2 --configfile studies/school.yaml
# One job per (DC, phase lag) -> {SCHOOL_RESULTS}/cases/DC{DC}_lag{lag}.json (+ .nc), one lone
# swimmer per DC (CoT ratios, the towing speed of the thrust map), the follower's thrust at fixed
# gaps per (DC, lag), the impingement check per resolution, a gathered CSV table and the figures.
from importlib import resources

import yaml

from panelsim.study.config import ConfigError, school_study_config

# package data, as the seed study's schema: a non-editable install has no workflow folder
SCHOOL_SCHEMA = resources.files("panelsim").joinpath("data", "school.schema.yaml")


def _school_config(raw):
    """The study's block, checked against its schema (one line naming the key, its value and
    what is allowed), with the quick preset merged over it (panelsim.study.config.school_study_config);
    its folders are not the seed study's."""
    try:
        return school_study_config(raw, yaml.safe_load(SCHOOL_SCHEMA.read_text()),
                                   seed_dirs=seed_folders())
    except ConfigError as e:
        raise WorkflowError(str(e)) from None


SCHOOL = _school_config(config)
SCHOOL_RESULTS = SCHOOL["results_dir"].rstrip("/")
SCHOOL_FIGURES = SCHOOL["figures_dir"].rstrip("/")
SCHOOL_DC = [float(x) for x in SCHOOL["DC"]]
SCHOOL_LAGS = [float(x) for x in SCHOOL["phase_lags_deg"]]
SCHOOL_MAP_LAGS = [float(x) for x in SCHOOL["thrust_map"]["lags_deg"]]
SCHOOL_TANDEM_N = [int(n) for n in SCHOOL["tandem"]["N"]]


def _dc(dc):
    return dc if isinstance(dc, str) else f"{float(dc):.2f}"      # a wildcard pattern or a value


def _lag(lag):
    return lag if isinstance(lag, str) else f"{float(lag):05.1f}"


def school_case(dc, lag):
    return f"{SCHOOL_RESULTS}/cases/DC{_dc(dc)}_lag{_lag(lag)}.json"


def school_lone(dc):
    return f"{SCHOOL_RESULTS}/lone/DC{_dc(dc)}.json"


def school_thrust_map(dc, lag):
    return f"{SCHOOL_RESULTS}/thrust_map/DC{_dc(dc)}_lag{_lag(lag)}.csv"


wildcard_constraints:
    dc=r"\d\.\d\d",
    lag=r"\d\d\d\.\d",
    n=r"\d+",


def school_targets():
    """Everything the study makes: the gathered table and the figures."""
    return [f"{SCHOOL_RESULTS}/school_table.csv"] + [
        f"{SCHOOL_FIGURES}/{name}.png" for name in
        ("school_gap", "school_cot_ratio", "school_thrust_map", "school_follower_thrust")]


rule school_case:
    """Leader and free follower from the initial gap to steady state, the cycle limit or the
    follower touching the leader (a result, status 'collided')."""
    output:
        school_case("{dc}", "{lag}"),
    log:
        f"{SCHOOL_RESULTS}/logs/cases/DC{{dc}}_lag{{lag}}.log",
    benchmark:
        f"{SCHOOL_RESULTS}/benchmarks/cases/DC{{dc}}_lag{{lag}}.tsv"
    params:
        DC=lambda w: float(w.dc),
        lag=lambda w: float(w.lag),
        lone=False,
        study=SCHOOL,
    threads: 1
    resources:
        mem_mb=2000,
        runtime=720,
    script:
        "../scripts/school_case.py"


rule school_lone:
    """The same swimmer alone (panelsim.simulate): CoT reference and towing speed."""
    output:
        school_lone("{dc}"),
    log:
        f"{SCHOOL_RESULTS}/logs/lone/DC{{dc}}.log",
    benchmark:
        f"{SCHOOL_RESULTS}/benchmarks/lone/DC{{dc}}.tsv"
    params:
        DC=lambda w: float(w.dc),
        lag=0.0,
        lone=True,
        study=SCHOOL,
    threads: 1
    resources:
        mem_mb=2000,
        runtime=720,
    script:
        "../scripts/school_case.py"


rule school_thrust_map:
    """Leader and follower towed at the lone swimmer's speed, the follower at fixed gaps."""
    input:
        lone=school_lone("{dc}"),
    output:
        school_thrust_map("{dc}", "{lag}"),
    log:
        f"{SCHOOL_RESULTS}/logs/thrust_map/DC{{dc}}_lag{{lag}}.log",
    benchmark:
        f"{SCHOOL_RESULTS}/benchmarks/thrust_map/DC{{dc}}_lag{{lag}}.tsv"
    params:
        DC=lambda w: float(w.dc),
        lag=lambda w: float(w.lag),
        study=SCHOOL,
    threads: 1
    resources:
        mem_mb=2000,
        runtime=720,
    script:
        "../scripts/school_thrust_map.py"


rule school_tandem:
    """The impingement check (towed tandem, clear gap 0.5 c) at resolution N = N_step."""
    output:
        f"{SCHOOL_RESULTS}/tandem/N{{n}}.nc",
    log:
        f"{SCHOOL_RESULTS}/logs/tandem/N{{n}}.log",
    benchmark:
        f"{SCHOOL_RESULTS}/benchmarks/tandem/N{{n}}.tsv"
    params:
        N=lambda w: int(w.n),
        study=SCHOOL,
    threads: 1
    resources:
        mem_mb=2000,
        runtime=720,
    script:
        "../scripts/school_tandem.py"


rule school_gather:
    input:
        cases=[school_case(dc, lag) for dc in SCHOOL_DC for lag in SCHOOL_LAGS],
        lone=[school_lone(dc) for dc in SCHOOL_DC],
    output:
        f"{SCHOOL_RESULTS}/school_table.csv",
    log:
        f"{SCHOOL_RESULTS}/logs/school_gather.log",
    threads: 1
    script:
        "../scripts/school_gather.py"


rule school_figures:
    input:
        table=f"{SCHOOL_RESULTS}/school_table.csv",
        thrust_map=[school_thrust_map(dc, lag) for dc in SCHOOL_DC for lag in SCHOOL_MAP_LAGS],
        tandem=[f"{SCHOOL_RESULTS}/tandem/N{n}.nc" for n in SCHOOL_TANDEM_N],
    output:
        gap=report(f"{SCHOOL_FIGURES}/school_gap.png", category="School",
                   caption="../report/school/school_gap.rst"),
        cot=report(f"{SCHOOL_FIGURES}/school_cot_ratio.png", category="School",
                   caption="../report/school/school_cot_ratio.rst"),
        thrust_map=report(f"{SCHOOL_FIGURES}/school_thrust_map.png", category="School",
                          caption="../report/school/school_thrust_map.rst"),
        tandem=report(f"{SCHOOL_FIGURES}/school_follower_thrust.png", category="School",
                      caption="../report/school/school_follower_thrust.rst"),
    log:
        f"{SCHOOL_RESULTS}/logs/school_figures.log",
    params:
        study=SCHOOL,
        dpi=SCHOOL["dpi"],
    threads: 1
    script:
        "../scripts/fig_school.py"


localrules:
    school_gather,
    school_figures,
