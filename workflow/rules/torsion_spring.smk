# The torsion-spring example study (studies/torsion_spring.yaml; issue 22 example 1), included by
# the Snakefile when the config says `study: torsion_spring`:
#   snakemake -j2 --configfile studies/torsion_spring.yaml
# A towed foil heaving at its leading edge, pitched only through a torsional spring there (the
# spring's base is not pitched: passive pitch driven by heave). One job per K* ->
# {TS_RESULTS}/cases/K{K*}.nc, gathered with Theodorsen's typical section
# (panelsim.theory.section_response, section_power) into {TS_RESULTS}/torsion_spring.nc, and one
# figure: thrust, power, efficiency and the pitch response against K*.
from importlib import resources

import yaml

from panelsim.study.config import ConfigError, torsion_spring_label, torsion_spring_study_config

# package data, as the seed study's schema: a non-editable install has no workflow folder
TS_SCHEMA = resources.files("panelsim").joinpath("data", "torsion_spring.schema.yaml")


def _torsion_spring_config(raw):
    """The study's block, checked against its schema (one line naming the key, its value and
    what is allowed) and every case built; its folders are not the seed study's."""
    try:
        return torsion_spring_study_config(raw, yaml.safe_load(TS_SCHEMA.read_text()),
                                           seed_dirs=seed_folders())
    except ConfigError as e:
        raise WorkflowError(str(e)) from None


TS = _torsion_spring_config(config)
TS_RESULTS = TS["results_dir"].rstrip("/")
TS_FIGURES = TS["figures_dir"].rstrip("/")
TS_LABELS = [torsion_spring_label(K) for K in TS["K_star"]]
TS_NC = f"{TS_RESULTS}/torsion_spring.nc"
TS_FIGURE = f"{TS_FIGURES}/torsion_spring.png"


wildcard_constraints:
    K=r"[0-9][0-9.e+-]*",


def torsion_spring_targets():
    """Everything the study makes: the gathered netCDF and the figure."""
    return [TS_NC, TS_FIGURE]


rule torsion_spring_case:
    """One stiffness: the towed heaving foil on its spring, n_cycles from rest."""
    output:
        f"{TS_RESULTS}/cases/K{{K}}.nc",
    log:
        f"{TS_RESULTS}/logs/cases/K{{K}}.log",
    benchmark:
        f"{TS_RESULTS}/benchmarks/cases/K{{K}}.tsv"
    params:
        K_star=lambda w: float(w.K),
        study=TS,
    threads: 1
    resources:
        mem_mb=1000,
        runtime=60,
    script:
        "../scripts/torsion_spring_case.py"


rule torsion_spring_gather:
    """Every K*'s last-cycle numbers beside the typical section's, and its curves over K*."""
    input:
        [f"{TS_RESULTS}/cases/K{label}.nc" for label in TS_LABELS],
    output:
        TS_NC,
    log:
        f"{TS_RESULTS}/logs/torsion_spring_gather.log",
    benchmark:
        f"{TS_RESULTS}/benchmarks/torsion_spring_gather.tsv"
    params:
        K_star=[float(K) for K in TS["K_star"]],
        study=TS,
    threads: 1
    script:
        "../scripts/torsion_spring_gather.py"


rule torsion_spring_figure:
    input:
        TS_NC,
    output:
        report(TS_FIGURE, category="Torsion spring",
               caption="../report/torsion_spring/torsion_spring.rst"),
    log:
        f"{TS_RESULTS}/logs/torsion_spring_figure.log",
    benchmark:
        f"{TS_RESULTS}/benchmarks/torsion_spring_figure.tsv"
    params:
        dpi=TS["dpi"],
    threads: 1
    script:
        "../scripts/fig_torsion_spring.py"


localrules:
    torsion_spring_gather,
    torsion_spring_figure,
