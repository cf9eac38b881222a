# Normalised CoT and efficiency vs the continuous swimmer at the same mean speed.


rule normalise:
    input:
        SWEEP,
    output:
        NORMALISED,
    log:
        f"{RESULTS}/logs/normalise.log",
    params:
        reference=reference_resolution(),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    script:
        "../scripts/normalise.py"
