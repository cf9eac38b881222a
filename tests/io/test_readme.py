"""The README's "Use from Python" example runs as written (kept working by this test)."""
import os
import re
from pathlib import Path

README = Path(__file__).resolve().parents[2] / "README.md"


def test_readme_python_example(tmp_path):
    text = README.read_text()
    section = text.split("## Use from Python", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        exec(compile(code, "README.md", "exec"), {})
    finally:
        os.chdir(cwd)
        import matplotlib.pyplot as plt

        plt.close("all")  # the example uses pyplot; leave no open figure for later tests
    assert (tmp_path / "case.nc").exists() and (tmp_path / "U.png").stat().st_size > 1000
