# Reproduction workflow of Akoz & Moored (2018): every case of the seed's sweep as its own job,
# gathered (results/sweep.nc), fitted (results/scaling.nc) and normalised (results/normalised.nc).
#
#   snakemake -j2                                  full study (195 seed cases + discretisation)
#   snakemake -j2 --config preset=quick            reduced sweep, low resolution -> results/quick/
#   snakemake -j2 --workflow-profile workflow/profiles/default     (rerun-incomplete, keep-going)
#   snakemake --workflow-profile workflow/profiles/slurm           (SLURM via the executor plugin)
import os

from snakemake.utils import min_version, validate

min_version("8.0")

configfile: os.path.join(workflow.basedir, "config.yaml")


include: "workflow/rules/common.smk"


rule all:
    default_target: True
    input:
        all_case_files(),
        SWEEP,
        SCALING,
        NORMALISED,
        # the seed's figures (workflow/rules/figures.smk; defined after this rule, hence lazy)
        lambda wildcards: figure_targets(),


include: "workflow/rules/simulate.smk"
include: "workflow/rules/gather.smk"
include: "workflow/rules/scaling.smk"
include: "workflow/rules/normalise.smk"
include: "workflow/rules/figures.smk"


# light rules run on the submitting host, also under the SLURM executor
localrules:
    all,
    gather,
    scaling,
    normalise,
    figures,


onsuccess:
    report_status()
