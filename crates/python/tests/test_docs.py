"""docs/python.md and docs/scale.md run as written: each page's ```python blocks, in order,
as one script in a fresh interpreter (effects registered by other tests are not there),
from a temporary copy of configs/ and docs/; each block prints the ```text block under it."""

import re
import shutil
import subprocess
import sys

import pytest

from conftest import ROOT

MARK = "----- next block -----"


def blocks(text):
    """(python code, expected output or None) of the page, in order."""
    fences = re.findall(r"```(\w*)\n(.*?)```", text, flags=re.S)
    out = []
    for k, (lang, body) in enumerate(fences):
        if lang == "python":
            shown = fences[k + 1][1] if k + 1 < len(fences) and fences[k + 1][0] == "text" else None
            out.append((body, shown))
    return out


@pytest.mark.parametrize("page, least", [("python.md", 5), ("scale.md", 1)])
def test_the_page_runs_as_written(tmp_path, page, least):
    for d in ("configs", "docs"):
        shutil.copytree(ROOT / d, tmp_path / d)
    found = blocks((ROOT / "docs" / page).read_text())
    assert len(found) >= least
    script = f"\nprint({MARK!r})\n".join(code for code, _ in found)
    (tmp_path / "page.py").write_text(script)
    p = subprocess.run([sys.executable, "page.py"], cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    printed = p.stdout.split(MARK + "\n")
    assert len(printed) == len(found)
    for (code, shown), got in zip(found, printed):
        if shown is not None:
            got_lines = [line.rstrip() for line in got.splitlines()]
            want = [line.rstrip() for line in shown.splitlines()]
            assert got_lines == want, f"\n{code}\nprinted:\n" + "\n".join(got_lines)
