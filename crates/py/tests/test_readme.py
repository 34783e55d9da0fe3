"""Every ```python snippet of README.md runs as written (from the repository's root)."""

import re

import pytest

from conftest import ROOT

SNIPPETS = re.findall(r"^```python\n(.*?)^```", (ROOT / "README.md").read_text(),
                      flags=re.S | re.M)


def test_the_readme_has_python_snippets():
    assert SNIPPETS


@pytest.mark.parametrize("i", range(len(SNIPPETS)))
def test_readme_python_snippet_runs(i, monkeypatch, capsys):
    monkeypatch.chdir(ROOT)
    exec(compile(SNIPPETS[i], f"README.md python snippet {i + 1}", "exec"), {"__name__": "readme"})
