"""The package's import graph: no cycle, and no layer imports one above it.

Dependencies run one way -- physics <- scenario and the control contract <- the plant and the
controllers <- the run loop <- the CLI -- and no import hides inside a function to get around
that: every import in a module, at its top or in a function, is walked.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import drillsim

SRC = Path(drillsim.__file__).parent

#: Lowest first. A module may import its own top-level package and anything in a lower layer.
LAYERS = (
    ("drillsim._numba", "drillsim._text", "drillsim._validate", "drillsim.units"),
    (
        "drillsim.drillstring",
        "drillsim.wellbore",
        "drillsim.formation",
        "drillsim.trajectory",
        "drillsim.indicators",
        "drillsim.directional",
        "drillsim.store",
    ),
    (
        "drillsim.mechanics",
        "drillsim.hydraulics",
        "drillsim.dynamics",
        "drillsim.bit",
        "drillsim.diagnosis",
    ),
    ("drillsim.scenario", "drillsim.interface", "drillsim.equipment"),
    ("drillsim.wells", "drillsim.io", "drillsim.rig_states"),
    ("drillsim.engine", "drillsim.automation"),
    (
        "drillsim.runner",
        "drillsim.report",
        "drillsim.analysis",
        "drillsim.gym",
        "drillsim.calibration",
        "drillsim.replay",
        "drillsim.warmup",
    ),
    ("drillsim.sweep", "drillsim.display", "drillsim.opcua", "drillsim.control"),
    ("drillsim.cli",),
    ("drillsim.__main__",),
)
LAYER = {name: i for i, names in enumerate(LAYERS) for name in names}


def _module_name(path: Path) -> str:
    parts = ("drillsim", *path.relative_to(SRC).with_suffix("").parts)
    return ".".join(parts[:-1]) if parts[-1] == "__init__" else ".".join(parts)


MODULES = {_module_name(p): p for p in SRC.rglob("*.py")}


def _resolve(name: str) -> str:
    """The module an import names: ``drillsim.x.y`` if that is a module, else its parent."""
    while name not in MODULES and "." in name:
        name = name.rsplit(".", 1)[0]
    return name


def imports_of(module: str) -> set[str]:
    """Every drillsim module ``module`` imports, anywhere in its body."""
    path = MODULES[module]
    return imports_in(path.read_text(), module, path.name == "__init__.py")


def imports_in(source: str, module: str, is_package: bool) -> set[str]:
    """The drillsim modules a module's source imports, anywhere in its body."""
    tree = ast.parse(source)
    package = module if is_package else module.rsplit(".", 1)[0]
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
                target = f"{base}.{node.module}" if node.module else base
            else:
                target = node.module or ""
            names = [f"{target}.{a.name}" for a in node.names] + [target]
        else:
            continue
        out |= {_resolve(n) for n in names if n.startswith("drillsim")}
    out.discard(module)
    out.discard("drillsim")
    return out


def _top(module: str) -> str:
    return ".".join(module.split(".")[:2])


def test_every_package_has_a_layer():
    missing = sorted({_top(m) for m in MODULES if m != "drillsim"} - set(LAYER))
    assert not missing, f"put these in a layer: {missing}"


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_upward_or_sideways_import(module):
    if module == "drillsim":
        return
    here = _top(module)
    bad = [
        m for m in sorted(imports_of(module)) if _top(m) != here and LAYER[_top(m)] >= LAYER[here]
    ]
    assert not bad, f"{module} (layer {LAYER[here]}) imports {bad}"


def test_no_import_cycle():
    graph = {m: imports_of(m) for m in MODULES}
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(m):
        state[m] = 1
        stack.append(m)
        for n in sorted(graph[m]):
            if state.get(n) == 1:
                cycle = [*stack[stack.index(n) :], n]
                pytest.fail("import cycle: " + " -> ".join(cycle))
            if n not in state:
                visit(n)
        stack.pop()
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m)


def test_the_walker_sees_hidden_and_relative_imports():
    # the check must be able to fail: an import hidden in a function, and a relative one,
    # are found and resolved to their modules
    src = (
        "import numpy\n"
        "def f():\n"
        "    from drillsim.runner import Runner\n"
        "    from ..interface import Setpoints\n"
    )
    found = imports_in(src, "drillsim.engine.simulator", is_package=False)
    assert found == {"drillsim.runner", "drillsim.interface"}
    here = _top("drillsim.engine.simulator")
    assert LAYER[_top("drillsim.runner")] > LAYER[here]  # this one would be refused


def _private_reads(source: str) -> list[str]:
    """Private names a test's source reaches: ``obj._name`` and ``from drillsim... import _x``."""
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Attribute):
            name = node.attr
            if name.startswith("_") and not name.startswith("__"):
                found.append(name)
        elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("drillsim"):
            found += [a.name for a in node.names if a.name.startswith("_")]
            found += [p for p in (node.module or "").split(".") if p.startswith("_")]
    return found


def test_no_test_reads_a_private_attribute():
    tests = Path(__file__).parents[1]
    bad = {
        str(p.relative_to(tests)): names
        for p in sorted(tests.rglob("*.py"))
        if (names := _private_reads(p.read_text()))
    }
    assert not bad, f"tests reaching private names: {bad}"
    # and the check can fail
    assert sorted(_private_reads("sim._sev(1, 2)\nfrom drillsim.x import _k\n")) == ["_k", "_sev"]
