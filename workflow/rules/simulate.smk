# One job per case -> {RESULTS}/cases/{case}.nc, after a numba-cache warm-up.


rule numba_warmup:
    """Compile (and cache) panelsim's numba kernels once, before parallel case jobs start, so
    that concurrent first compilations cannot collide in the cache.

    Why a fixed shell template, no params and an ancient() flag: when this job has to re-run
    while the flag exists, Snakemake (9.27) masks every job downstream of it and then skips
    those whose input is ancient() -- including missing cases. So this rule must re-run only
    when its flag is missing, and common.smk restores the flag when finished cases exist."""
    output:
        WARMUP_FLAG,
    log:
        f"{RESULTS}/logs/numba_warmup.log",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    shell:
        "NUMBA_NUM_THREADS={threads} OMP_NUM_THREADS={threads} OPENBLAS_NUM_THREADS={threads} "
        "{PYTHON} {WARMUP_SCRIPT} {output} --wake-method {config[numerics][wake_method]} "
        "> {log} 2>&1"


rule simulate:
    """One self-propelled swimmer case (panelsim.simulate). A case that fails physically, or
    whose parameters are refused, is recorded as a placeholder with status_code = 2; any other
    error fails the job loudly. The output is written atomically."""
    input:
        # ancient(): a re-made warm-up flag never makes finished cases out of date; the flag
        # lives beside the case files, so it is gone only when they are.
        warmup=ancient(WARMUP_FLAG),
    output:
        case_file("{case}"),
    log:
        f"{RESULTS}/logs/simulate/{{case}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/simulate/{{case}}.tsv"
    params:
        case=case_params,
        numerics=NUMERICS,
        jobs_dir=JOBS_DIR,
    threads: 1
    resources:
        mem_mb=2000,
        runtime=720,
    script:
        "../scripts/simulate_case.py"
