# Configuration checking, the case table and helpers shared by every rule file.
import sys

sys.path.insert(0, workflow.basedir)  # import panelsim from this checkout even if not installed

from panelsim import sweep as _sweep

PYTHON = sys.executable
WARMUP_SCRIPT = os.path.join(workflow.basedir, "workflow", "scripts", "warmup.py")
SCHEMA = os.path.join(workflow.basedir, "workflow", "schemas", "config.schema.yaml")

# 1. JSON Schema + preset + panelsim.params.RANGES: a bad config stops here, before any job,
#    with one line naming the key and the allowed values.
try:
    _effective = _sweep.effective_config(dict(config), _sweep.load_schema(SCHEMA))
except _sweep.ConfigError as _e:
    raise WorkflowError(str(_e)) from None
config.clear()
config.update(_effective)
# 2. Snakemake's own validation of the effective config (fills any remaining defaults).
validate(config, SCHEMA)

RESULTS = config["results_dir"].rstrip("/")
NUMERICS = dict(config["numerics"])
CASES = _sweep.case_table(config)          # {case_id: {Li, f, DC, A_star, N, N_step, blocks}}
CASE_IDS = list(CASES)

SWEEP = f"{RESULTS}/sweep.nc"
SCALING = f"{RESULTS}/scaling.nc"
NORMALISED = f"{RESULTS}/normalised.nc"
# kept beside the case files (deleted only with them); an input of every case marked ancient()
WARMUP_FLAG = f"{RESULTS}/cases/.numba_warmup.done"



wildcard_constraints:
    case=_sweep.CASE_ID_PATTERN,


def case_file(case):
    return f"{RESULTS}/cases/{case}.nc"


def all_case_files(wildcards=None):
    return [case_file(c) for c in CASE_IDS]


def _restore_warmup_flag():
    """If the warm-up flag was deleted while finished cases remain, put it back instead of letting a re-run of the warm-up make every finished case look outdated:
    those cases already ran, so the numba cache has been built before."""
    if os.path.exists(WARMUP_FLAG):
        return
    done = [c for c in CASE_IDS if os.path.exists(case_file(c))]
    if done:
        os.makedirs(os.path.dirname(WARMUP_FLAG), exist_ok=True)
        with open(WARMUP_FLAG, "w") as fh:
            fh.write(f"restored: {len(done)} finished cases found, warm-up not repeated\n")


_restore_warmup_flag()


def case_params(wildcards):
    """Parameters of one case: its row of the case table (for the params: directive)."""
    row = CASES[wildcards.case]
    return {k: row[k] for k in ("Li", "A_star", "DC", "f", "N", "N_step")}


def case_blocks():
    return {c: list(row["blocks"]) for c, row in CASES.items()}


def reference_resolution():
    return {"N": int(NUMERICS["N"]), "N_step": int(NUMERICS["N_step"])}


def report_status():
    """After a successful run: how many cases converged, which did not, which failed."""
    if not os.path.exists(SWEEP):
        return
    try:
        import xarray as xr
        with xr.open_dataset(SWEEP) as ds:
            print("panelsim sweep: " + _sweep.status_summary(ds), file=sys.stderr)
    except Exception as e:  # a summary must never fail a finished run
        print(f"panelsim sweep: could not summarise {SWEEP}: {e}", file=sys.stderr)
