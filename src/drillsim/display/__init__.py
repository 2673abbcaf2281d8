"""The rig display: the driller's screens in a web browser, live or replayed.

``drillsim serve`` starts it (:mod:`drillsim.cli`); :func:`~drillsim.display.app.create_app`
is the ASGI app over a :class:`~drillsim.display.session.LiveSession` or a
:class:`~drillsim.display.session.ReplaySession`. It needs the ``display`` extra (FastAPI and
uvicorn); the page is static files shipped with the package.
"""

from drillsim.display.session import LiveSession, OperatorError, ReplaySession

__all__ = ["LiveSession", "OperatorError", "ReplaySession"]
