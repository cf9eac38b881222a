# All per-case files -> one dataset along `case` (scalars only; unconverged/failed kept, flagged).


rule check_cases:
    """Every case file against its case id and the config (case_hash, docs/method.md §8.2),
    before gather runs -- so a bad file fails here, sweep.nc is left as it was, and the bad file
    is moved to cases/rejected/<case>.<timestamp>.rejected.nc and named in
    cases/rejected/rejections.log, an input of gather: the next run, whatever its target,
    re-simulates that case and gathers again."""
    input:
        all_case_files,
    output:
        CHECKED_FLAG,
    log:
        f"{RESULTS}/logs/check_cases.log",
    params:
        case_ids=CASE_IDS,
        cases=case_rows(),
        numerics=NUMERICS,
        rejected=REJECTED_DIR,
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    script:
        "../scripts/check_cases.py"


rule gather:
    input:
        cases=all_case_files,
        checked=CHECKED_FLAG,
        rejections=rejections_input,
    output:
        SWEEP,
    log:
        f"{RESULTS}/logs/gather.log",
    params:
        case_ids=CASE_IDS,
        cases=case_rows(),
        numerics=NUMERICS,
        rejected=REJECTED_DIR,
        blocks=case_blocks(),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    script:
        "../scripts/gather.py"
