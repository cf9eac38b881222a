# Scaling-law fits (c1..c5 with standard errors), predicted U and CoT, R_U and R_CoT.


rule scaling:
    input:
        SWEEP,
    output:
        SCALING,
    log:
        f"{RESULTS}/logs/scaling.log",
    params:
        reference=reference_resolution(),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    script:
        "../scripts/scaling.py"
