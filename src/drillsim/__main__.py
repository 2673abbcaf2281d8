"""``python -m drillsim``: the ``drillsim`` command."""

from drillsim.cli import app

if __name__ == "__main__":
    app(prog_name="drillsim")
