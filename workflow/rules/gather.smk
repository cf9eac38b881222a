# All per-case files -> one dataset along `case` (scalars only; unconverged/failed kept, flagged).


rule gather:
    input:
        all_case_files,
    output:
        SWEEP,
    log:
        f"{RESULTS}/logs/gather.log",
    params:
        case_ids=CASE_IDS,
        blocks=case_blocks(),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    script:
        "../scripts/gather.py"
