"""The package's own module: its version, read lazily."""

from __future__ import annotations

import importlib.metadata
import re
import subprocess
import sys
import tomllib

import pytest

import drillsim
from tests.conftest import ROOT


def test_the_version_is_the_installed_distributions():
    # the metadata pip wrote, read here on its own: the package must not make up its own
    assert drillsim.__version__ == importlib.metadata.version("drillsim")
    assert "__version__" in drillsim.__all__


def test_importing_the_package_does_not_read_the_metadata_until_asked():
    # a fresh interpreter, so that nothing else has imported importlib.metadata before
    code = (
        "import sys, drillsim\n"
        "before = 'importlib.metadata' in sys.modules\n"
        "v = drillsim.__version__\n"
        "print(before, 'importlib.metadata' in sys.modules, v)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout.split()
    assert out[:2] == ["False", "True"]
    assert out[2] == importlib.metadata.version("drillsim")


def test_an_unknown_attribute_is_an_attribute_error_naming_it():
    with pytest.raises(AttributeError, match="'no_such_thing'"):
        drillsim.no_such_thing
    # and hasattr, which relies on AttributeError, says no rather than raising
    assert not hasattr(drillsim, "no_such_thing")


def test_the_license_is_declared_as_an_spdx_expression():
    # PEP 639: setuptools deprecates the older table form (``license = {text = ...}``) and
    # says builds that use it stop being supported after 2027-02-18; the metadata pip wrote
    # carries the expression and the license file
    meta = importlib.metadata.metadata("drillsim")
    assert meta["License-Expression"] == "Apache-2.0"
    assert "LICENSE" in (meta.get_all("License-File") or [])


#: left to the resolver in the oldest-versions run (the test extras need newer ones)
UNPINNED = {"pydantic", "rich"}


def _release(version: str) -> tuple[int, ...]:
    """``"2.0"`` and ``"2.0.0"`` name the same release."""
    parts = [int(x) for x in version.split(".")]
    return tuple(parts + [0] * (3 - len(parts)))


def test_the_oldest_versions_ci_runs_on_are_the_declared_lower_bounds():
    # .ci/run runs the fast suite with .ci/minimum-versions.txt as constraints: a lower bound
    # raised or lowered in pyproject.toml without it would claim support nobody tested
    deps = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["dependencies"]
    lower = {}
    for dep in deps:
        m = re.fullmatch(r"([A-Za-z0-9_.-]+)>=([0-9][0-9.]*)", dep)
        assert m, f"{dep!r}: each dependency is written name>=lowest"
        lower[m[1].lower()] = m[2]
    pins = {}
    for line in (ROOT / ".ci" / "minimum-versions.txt").read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            name, _, version = line.partition("==")
            pins[name.strip().lower()] = version.strip()
    assert set(pins) == set(lower) - UNPINNED
    for name, version in pins.items():
        assert _release(version) == _release(lower[name]), (
            f"{name}: pyproject.toml says >={lower[name]}, the oldest-versions run pins {version}"
        )
