"""The package's own module: its version, read lazily."""

from __future__ import annotations

import importlib.metadata
import subprocess
import sys

import pytest

import drillsim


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
