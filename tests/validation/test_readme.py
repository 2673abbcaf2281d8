"""The README's Python examples run as written, so the first code a user copies works.

Each ```python block of the README is executed on its own, in a fresh namespace, from an
empty folder (a run store it makes lands there, not in the project). The reference data's
path, written in the README as ``../shared/data`` (the folder beside the project), is pointed
at the data the other validation cases read; a block that reads it is skipped without it. The
blocks that drill a well to TD are marked slow, as the other full-well runs.
"""

from __future__ import annotations

import re

import pytest

from tests.conftest import ROOT, shared_path

README = ROOT / "README.md"
_BLOCK = re.compile(r"^```python\n(.*?)^```", re.S | re.M)


def python_blocks(text: str) -> list[str]:
    """The README's Python code blocks, in order."""
    return _BLOCK.findall(text)


BLOCKS = python_blocks(README.read_text(encoding="utf-8")) if README.exists() else []


def test_the_readme_has_its_python_examples():
    # the parse must find them, or the test below would pass on nothing: the README shows the
    # simulator, a controller in the run loop, the physics library and the Gymnasium env
    if not README.exists():
        pytest.skip(f"no README at {README} (an installed copy without the sources)")
    joined = "\n".join(BLOCKS)
    assert len(BLOCKS) >= 4
    for name in ("Simulator(", "Runner(", "torque_drag(", "gymnasium.make("):
        assert name in joined, name


def test_the_examples_that_drill_a_well_are_told_apart():
    # the README's simulator and run-loop examples drill the short well to TD: they run with
    # the slow tests, the others with the fast suite
    assert [_drills_a_well(b) for b in BLOCKS].count(True) >= 2
    assert not _drills_a_well("from drillsim.mechanics import torque_drag\n")


def test_the_block_parser_reads_only_python_blocks():
    text = "x\n```bash\nls\n```\n```python\na = 1\n```\ntext\n```python\nb = 2\n```\n"
    assert python_blocks(text) == ["a = 1\n", "b = 2\n"]


def _drills_a_well(code: str) -> bool:
    """The block drills a well to TD (a few seconds): a full-well run, so marked slow."""
    return "while not m.done" in code or ".run()" in code


@pytest.mark.parametrize(
    "code",
    [pytest.param(b, marks=pytest.mark.slow) if _drills_a_well(b) else b for b in BLOCKS],
    ids=[f"block{i}-{b.split(chr(10), 1)[0][:40]}" for i, b in enumerate(BLOCKS)],
)
def test_a_readme_example_runs(code, tmp_path, monkeypatch, capsys):
    if "../shared/data" in code:
        data = shared_path()
        code = code.replace("../shared/data", data.as_posix())
    monkeypatch.chdir(tmp_path)
    namespace: dict = {"__name__": "__readme__"}
    exec(compile(code, str(README), "exec"), namespace)
    # what it printed is finite text, not a NaN where a number was shown
    assert "nan" not in capsys.readouterr().out.lower().split()
