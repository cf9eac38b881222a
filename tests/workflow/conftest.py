"""Fixtures of the workflow tests (helpers live in workflow_helpers.py)."""
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))


@pytest.fixture
def workdir(tmp_path):
    """A scratch working directory for one Snakemake run (-d)."""
    return tmp_path
