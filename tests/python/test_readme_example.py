"""The five-line fmpy example of the README, run exactly as printed there."""

import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_readme_fmpy_example_runs_and_prints_what_the_readme_says(monkeypatch, capsys):
    readme = (ROOT / "README.md").read_text()
    block = re.search(r"<!-- fmpy-example -->\s*```python\n(.*?)```", readme, re.S)
    assert block, "README.md lost its fmpy example"
    code = block.group(1)
    assert len(code.strip().splitlines()) <= 5
    monkeypatch.chdir(ROOT)
    scope = {}
    exec(compile(code, "README.md", "exec"), scope)
    result = scope["result"]
    assert abs(result["vx_est"][-1] - 22.0) < 0.5
    assert result["mu_est"][-1] == 0.5 and not result["mu_informed"][-1]
    claimed = re.search(r"It prints `([^`]+)`", readme).group(1)
    # fmpy first warns about the inputs the table leaves out (the README says so)
    printed = capsys.readouterr().out.strip().splitlines()[-1]
    assert printed == claimed, f"the README says it prints {claimed!r}, it prints {printed!r}"
