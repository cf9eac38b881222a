# Placeholder: the figures issue fills this in (outputs, script). It depends on the three
# results files and nothing else. Request it explicitly: `snakemake -j2 figures`.


rule figures:
    input:
        SWEEP,
        SCALING,
        NORMALISED,

