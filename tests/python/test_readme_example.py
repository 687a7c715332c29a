"""The README's Python example (src/python/examples/readme_example.py) runs, reports zero violations,
and is the text the README shows, so it cannot go stale."""

import os
import pathlib
import re
import subprocess
import sys

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "src" / "python" / "examples" / "readme_example.py"


def test_the_example_runs_and_the_cup_never_violates():
    out = subprocess.run([sys.executable, str(EXAMPLE)], check=True, capture_output=True, text=True,
                         env=os.environ, timeout=120).stdout
    assert re.search(r"^violations: 0$", out, re.M), out
    assert re.search(r"^certify: (certified|relaxed)", out, re.M), out


def test_the_example_is_under_30_lines():
    assert len(EXAMPLE.read_text().splitlines()) < 30


def test_the_readme_shows_the_example_verbatim(repo):
    readme = (repo / "README.md").read_text()
    begin, end = "<!-- python-example begin -->", "<!-- python-example end -->"
    assert begin in readme and end in readme, "README.md lost its python-example markers"
    shown = readme.split(begin, 1)[1].split(end, 1)[0]
    code = shown.split("```python\n", 1)[1].split("```", 1)[0]
    assert code == EXAMPLE.read_text()
