"""The Snakemake report's figure captions are figures/README.md's rows, kept in sync: the caption
files (workflow/report/figures/<label>.rst) are what report_captions.py makes from the README,
one per figure of the workflow. (The report itself is built in test_figures.py for the quick
preset with the real solver, and in test_hardening.py with the synthetic simulator.)"""
import importlib.util
import re

import pytest

from workflow_helpers import REPO, snakemake

SCRIPT = REPO / "workflow" / "scripts" / "report_captions.py"


def _captions_module():
    spec = importlib.util.spec_from_file_location("report_captions", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_captions_are_in_sync_with_figures_readme():
    mod = _captions_module()
    want = mod.captions((REPO / "figures" / "README.md").read_text())
    labels = re.search(r"FIG_LABELS = \[(.*?)\]", (REPO / "workflow" / "rules" / "figures.smk")
                       .read_text(), re.S).group(1)
    labels = re.findall(r'"(\w+)"', labels)
    # the figures of generic studies (workflow/rules/generic.smk) have their rows too
    generic = re.search(r"GENERIC_FIG_LABELS = \[(.*?)\]", (REPO / "workflow" / "rules" /
                                                            "generic.smk").read_text(), re.S)
    labels += re.findall(r'"(\w+)"', generic.group(1))
    assert sorted(want) == sorted(labels)          # one README row per figure the workflow makes
    for label, text in want.items():
        path = REPO / "workflow" / "report" / "figures" / f"{label}.rst"
        assert path.read_text() == text, f"{path} is stale: run python {SCRIPT.relative_to(REPO)}"
    assert mod.main(["--check"]) == 0


def test_captions_are_valid_restructuredtext():
    import docutils.core
    import docutils.utils
    for path in sorted((REPO / "workflow" / "report" / "figures").glob("*.rst")):
        # halt on warnings: a stray |...| (substitution) or trailing _ (reference) would be one
        docutils.core.publish_doctree(path.read_text(), settings_overrides={
            "halt_level": docutils.utils.Reporter.WARNING_LEVEL, "report_level": 5})


def test_readme_documents_the_quick_presets_report_command():
    """Issue 20 §1.3: the README's report command for the quick preset names the preset (the
    command test_figures.py::test_quick_report runs after `snakemake -j2 --config preset=quick`)."""
    readme = (REPO / "README.md").read_text()
    assert "snakemake --report report.html --config preset=quick" in readme
    figures_test = (REPO / "tests" / "workflow" / "test_figures.py").read_text()
    assert '"--report", "report.html", "--config", "preset=quick"' in figures_test


@pytest.mark.workflow
def test_report_without_results_says_which_command_in_one_line(workdir):
    """The README's plain `snakemake --report report.html` where only the quick preset ran: one
    line naming what is missing and the command that reports the quick run (was: ~240 warnings,
    then "scaling_table.html ... does not exist")."""
    (workdir / "results" / "quick").mkdir(parents=True)
    (workdir / "results" / "quick" / "sweep.nc").write_bytes(b"")   # the quick run's output
    r = snakemake(workdir, "--report", "report.html", timeout=300)
    out = r.stdout + r.stderr
    assert r.returncode != 0
    lines = [line for line in out.splitlines() if line.startswith("panelsim: no report")]
    assert len(lines) == 1, out[-3000:]
    assert "results/sweep.nc does not exist" in lines[0]
    assert "snakemake --report report.html --config preset=quick" in lines[0]
    assert len(out.splitlines()) < 30 and not (workdir / "report.html").exists()
