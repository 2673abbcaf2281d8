"""The rig over OPC UA: an outside controller reads the sensors and writes the setpoints.

:class:`RigServer` serves a run (a :class:`~drillsim.runner.Runner` whose controller is what
the clients write) with `asyncua <https://github.com/FreeOpcUa/opcua-asyncio>`_. The address
space, under ``Objects/DrillingRig`` in the namespace ``urn:drillsim:rig``:

- ``Rig``, ``Bit``, ``Hole``, ``Mud``: every reading of
  :class:`~drillsim.interface.Measurements`, each a ``Double`` with its unit as
  ``EngineeringUnits`` (``EUInformation``, UNECE codes), a source timestamp (the run's start
  plus the simulated time) and a status code. Browse names are the D-WIS signal prototypes
  (DDHub semantic vocabulary, ``SignalPrototypes``) where there is one: ``HookLoad``,
  ``HookPosition``, ``SurfaceRPM``, ``SurfaceTorque``, ``SPP``, ``FlowRateIn``,
  ``FlowRateOut``, ``BitDepth``, ``HoleDepth``, ``WOB``, ``ROP``, ``DownholeRPM``,
  ``Inclination``, ``Azimuth``; drillsim's own names where it has none (``Toolface``,
  ``MWDDepth``, ``RigState``, ``Clipped``).
- ``SetPoints``: what the controller commands (:class:`~drillsim.interface.Setpoints`),
  writable with a user and password: ``WOB``, ``SurfaceRPM``, ``FlowRateIn``, ``ROPLimit``,
  ``HookVelocity`` with ``HookVelocityControl`` (off: the rig's own WOB control),
  ``Toolface``, ``SteeringRatio``, ``SoftTorque``, ``OnBottom``.
- ``DrillerLimits``: ``WOBMax``, ``SurfaceRPMMax``, ``FlowRateInMax``, ``ROPMax``,
  ``HookVelocityMax`` (0 lifts one), clipping whatever the controller writes.
- ``Survey``: the latest station (``MeasuredDepth``, ``Inclination``, ``Azimuth``,
  ``Accepted``) and the stations taken at the last step (arrays).
- ``Alarms``: ``LastEvent``, ``EventCount``.
- ``Simulation``: ``Time``, ``Step``, ``Done``, ``Clock``, ``Scenario`` (YAML), ``Summary``
  (JSON at the end) and the method ``Advance(steps)`` of the lock-step clock.

Clocks: ``external`` -- the run steps only when a client calls ``Advance``, with the setpoints
as written (deterministic: the same client and seed give the same well); ``wall`` -- the run
steps by itself at ``realtime`` times the wall clock.

Security: anonymous clients browse and read; writing and ``Advance`` need the user and
password (``UserNameIdentityToken``). Without a certificate the server offers the
``None`` security policy only, and a password crosses the wire as it is: fit for loopback.
With one (``certificate`` and ``private_key``; :func:`self_signed_certificate` makes a pair)
it offers ``Basic256Sha256`` with ``SignAndEncrypt`` only, and every message, the password
among them, is signed and encrypted. A write out of range, NaN or of the wrong type is
refused with a Bad status code (``BadOutOfRange``, ``BadTypeMismatch``); the refusal, with
its reason, is recorded in the run store as an ``opcua`` event, and the run goes on.
"""

from __future__ import annotations

import asyncio
import contextlib
import hmac
import json
import math
import os
import shelve
import shutil
import sys
import tempfile
import threading
import time
import warnings
from dataclasses import dataclass
from datetime import datetime, timedelta
from importlib.metadata import version
from pathlib import Path

from asyncua import Server, ua
from asyncua.crypto.permission_rules import PermissionRuleset, User, UserRole

from drillsim._validate import as_scalar
from drillsim.interface import Measurements, RigState, SetpointError, Setpoints
from drillsim.runner import SETPOINT_LIMITS

__all__ = [
    "NAMESPACE",
    "READINGS",
    "SETPOINTS",
    "NodeController",
    "RigServer",
    "address_space_cache",
    "address_space_shelf",
    "close_address_space",
    "init_server",
    "self_signed_certificate",
]

NAMESPACE = "urn:drillsim:rig"
#: Beside a display, the longest wall time between two publications of the readings [s].
PUBLISH_EVERY = 0.05
#: A node of the standard address space every shelf of it holds (``Server``, i=2253).
_SHELF_PROBE = "i=2253"
#: A shelf's build folder this old [s] was left by a process that died building it.
_STALE_BUILD = 3600.0


def address_space_cache() -> Path:
    """The folder of the cached standard address space: the user's cache folder
    (``platformdirs``; ``$XDG_CACHE_HOME/drillsim`` or ``~/.cache/drillsim`` on Linux), one
    shelf per asyncua version and Python."""
    import platformdirs

    key = f"asyncua-{version('asyncua')}-py{sys.version_info[0]}.{sys.version_info[1]}"
    return Path(platformdirs.user_cache_dir("drillsim")) / "opcua-address-space" / key


def _shelf_readable(shelf: Path) -> bool:
    """Whether ``shelf`` is there as asyncua looks for it (the file or its ".db") and opens
    and gives back the ``Server`` node."""
    if not (shelf.is_file() or shelf.with_suffix(".db").is_file()):
        return False
    try:
        with shelve.open(str(shelf), "r") as s:
            return s[_SHELF_PROBE] is not None
    except Exception:  # half-written, damaged or from another build: not used
        return False


#: One shelf made at a time in a process: dbm picks its module on the first open, and two
#: threads opening their first shelves at once can find a half-imported one.
_SHELF_LOCK = threading.Lock()


def _make_shelf(folder: Path) -> None:
    """Make the shelf of the standard address space as ``folder``: built in a private folder
    beside it and moved into place whole, so that no process ever reads half of one. A shelf
    once in place is never changed or removed (dbm.dumb opens its data file again at every
    read, so a server reading it would break); where another process moved its shelf into
    place first, that one stands. A failure leaves no shelf and raises nothing. Blocks for
    about 3 s: run in a thread."""
    with _SHELF_LOCK:
        if folder.exists():  # made meanwhile by another server of this process
            return
        try:
            folder.parent.mkdir(parents=True, exist_ok=True)
            # what a process killed while building left (20 MB each): an hour old, no build
            # still under way
            for stale in folder.parent.glob(".build-*"):
                with contextlib.suppress(OSError):  # OSError: removed meanwhile
                    if time.time() - stale.stat().st_mtime > _STALE_BUILD:
                        shutil.rmtree(stale, ignore_errors=True)
            build = Path(tempfile.mkdtemp(dir=folder.parent, prefix=".build-"))
        except OSError:
            return
        try:
            # asyncua's own path: fill an address space from its generated code and shelve it
            # -- in a server of its own, so that a failure here leaves the served one untouched
            asyncio.run(Server().iserver.load_standard_address_space(build / "aspace"))
            # asyncua takes the shelf for present when the file itself or its ".db" exists
            # (gdbm, sqlite3, ndbm); where this Python has only dbm.dumb, the shelf is
            # "aspace.dat" and "aspace.dir" and the check would never see it: an empty file
            # under the shelf's own name makes it (shelve finds the dumb files first)
            if not (build / "aspace").exists() and not (build / "aspace.db").exists():
                (build / "aspace").touch()
            with contextlib.suppress(OSError):  # OSError: a shelf is there already
                os.rename(build, folder)
        except Exception:
            return
        finally:
            shutil.rmtree(build, ignore_errors=True)


async def init_server(server: Server, cache: Path | None = None) -> None:
    """``server.init()`` with the standard address space read from a shelf in the user's
    cache (:func:`address_space_cache`, or the folder ``cache``) rather than built from
    asyncua's code.

    Building the standard address space takes 1.4 s at every start of a server; reading it
    from its shelf (asyncua's ``Server.init(shelf_file)``, nodes unpickled as they are read)
    takes 0.1-0.2 s. The first start on a machine makes the shelf (about 3 s, once per
    asyncua version and Python). Where the cache folder cannot be written the server starts
    as asyncua's ``init()`` starts it; so it does beside a shelf that does not read back,
    with a warning naming the folder to remove.

    Parameters
    ----------
    server : asyncua.Server
        Not initialised yet.
    cache : str or Path, optional
        The shelf's folder; :func:`address_space_cache` if None.
    """
    try:
        folder = address_space_cache() if cache is None else Path(cache)
    except Exception:  # no cache folder can be named on this machine
        folder = None
    shelf = None
    if folder is not None:
        if not folder.exists():
            await asyncio.to_thread(_make_shelf, folder)
        if _shelf_readable(folder / "aspace"):
            shelf = folder / "aspace"
        elif folder.is_dir():
            warnings.warn(
                f"the cached OPC UA address space in {folder} does not read back and is not "
                "used; remove the folder to have it made again",
                RuntimeWarning,
                stacklevel=2,
            )
    await server.init(shelf)


def close_address_space(server: Server) -> None:
    """Close the shelf a server read its standard address space from (:func:`init_server`).

    asyncua opens the shelf at ``init`` and never closes it; the garbage collector closes it
    later, on whichever thread it runs. Under Python 3.13, whose shelves are sqlite files by
    default, a close from another thread than the one that opened it fails, and the
    connection is reported unclosed. Called on the server's own loop after it stops, or
    fails to stop (:meth:`RigServer.stop`); a server that built its space without a shelf, or
    an asyncua that keeps it elsewhere, is left as it is.
    """
    shelf = address_space_shelf(server)
    if shelf is not None:
        shelf.close()


def address_space_shelf(server: Server) -> shelve.Shelf | None:
    """The shelf a server reads its standard address space from, None if it built the space
    without one (or keeps it where this asyncua does not)."""
    nodes = getattr(getattr(server.iserver, "aspace", None), "_nodes", None)
    source = getattr(nodes, "source", None)
    return source if isinstance(source, shelve.Shelf) else None


@dataclass(frozen=True)
class _Var:
    folder: str
    name: str  # browse name
    field: str  # Measurements / Setpoints field
    unit: str  # display symbol
    unece: str  # UNECE common code (OPC UA EUInformation)
    description: str


#: The readings: (folder, browse name, Measurements field, unit, UNECE code, description).
READINGS: tuple[_Var, ...] = (
    _Var("Rig", "HookLoad", "hookload", "N", "NEW", "hookload from the deadline sensor"),
    _Var("Rig", "HookPosition", "block_position", "m", "MTR", "block height above the floor"),
    _Var("Rig", "SurfaceRPM", "surface_rpm", "rpm", "RPM", "top-drive speed"),
    _Var("Rig", "SurfaceTorque", "surface_torque", "N.m", "NU", "top-drive torque"),
    _Var("Mud", "SPP", "spp", "Pa", "PAL", "standpipe pressure"),
    _Var("Mud", "FlowRateIn", "flow_in", "m3/s", "MQS", "pump flow in"),
    _Var("Mud", "FlowRateOut", "flow_out", "m3/s", "MQS", "flow out"),
    _Var("Bit", "BitDepth", "bit_depth", "m", "MTR", "bit measured depth"),
    _Var("Bit", "WOB", "wob", "N", "NEW", "surface WOB (off-bottom less on-bottom hookload)"),
    _Var("Bit", "ROP", "rop", "m/s", "MTS", "rate of penetration"),
    _Var("Bit", "DownholeRPM", "mwd_bit_rpm", "rpm", "RPM", "MWD downhole speed"),
    _Var("Hole", "HoleDepth", "hole_depth", "m", "MTR", "hole measured depth"),
    _Var("Hole", "MWDDepth", "mwd_depth", "m", "MTR", "measured depth of the MWD sensor"),
    _Var("Hole", "Inclination", "mwd_inc", "deg", "DD", "MWD inclination"),
    _Var("Hole", "Azimuth", "mwd_azi", "deg", "DD", "MWD azimuth"),
    _Var("Hole", "Toolface", "mwd_toolface", "deg", "DD", "MWD toolface"),
)
#: The setpoints: (folder, browse name, Setpoints field, unit, UNECE code, description).
SETPOINTS: tuple[_Var, ...] = (
    _Var("SetPoints", "WOB", "wob", "N", "NEW", "weight on bit for the rig's WOB control"),
    _Var("SetPoints", "SurfaceRPM", "rpm", "rpm", "RPM", "top-drive speed"),
    _Var("SetPoints", "FlowRateIn", "flow_rate", "m3/s", "MQS", "pump rate"),
    _Var("SetPoints", "ROPLimit", "rop_max", "m/s", "MTS", "largest ROP the WOB control drills"),
    _Var("SetPoints", "HookVelocity", "block_speed", "m/s", "MTS", "block lowering speed"),
    _Var("SetPoints", "Toolface", "toolface", "deg", "DD", "steering toolface"),
    _Var("SetPoints", "SteeringRatio", "steering_ratio", "-", "C62", "steering ratio"),
)
_BOOL_SETPOINTS = {
    "SoftTorque": "soft_torque",
    "OnBottom": "on_bottom",
    "HookVelocityControl": None,  # on: HookVelocity drives the block; off: block_speed None
}
#: Driller's limits (``Runner.set_limits``): browse name, limit, unit, UNECE code.
LIMITS = (
    ("WOBMax", "wob_max", "N", "NEW"),
    ("SurfaceRPMMax", "rpm_max", "rpm", "RPM"),
    ("FlowRateInMax", "flow_max", "m3/s", "MQS"),
    ("ROPMax", "rop_max", "m/s", "MTS"),
    ("HookVelocityMax", "block_speed_max", "m/s", "MTS"),
)


def _unit_id(code: str) -> int:
    """OPC UA Part 8: a UNECE common code's UnitId, its characters as bytes."""
    uid = 0
    for ch in code:
        uid = (uid << 8) | ord(ch)
    return uid


def _eu(unit: str, code: str) -> ua.EUInformation:
    return ua.EUInformation(
        NamespaceUri="http://www.opcfoundation.org/UA/units/un/cefact",
        UnitId=_unit_id(code),
        DisplayName=ua.LocalizedText(unit),
        Description=ua.LocalizedText(unit),
    )


class NodeController:
    """The controller of a run served over OPC UA: the setpoints as the clients wrote them."""

    def __init__(self):
        self.setpoints = Setpoints(on_bottom=False)

    def reset(self) -> None:
        pass

    def step(self, m: Measurements) -> Setpoints:
        return self.setpoints


class _Users:
    """Anonymous readers; one user with a password for the writes and the clock."""

    def __init__(self, user: str, password: str):
        self.user, self.password = user, password

    def get_user(self, iserver, username=None, password=None, certificate=None):
        if username is None:
            return User(role=UserRole.Anonymous)
        # compared in constant time, as the display compares its token: how long a refusal
        # takes says nothing of how much of the password was right
        same_user = hmac.compare_digest(str(username).encode(), self.user.encode())
        same_password = hmac.compare_digest(str(password or "").encode(), self.password.encode())
        if same_user and same_password:
            return User(role=UserRole.User, name=username)
        return None  # wrong credentials: the session is refused


class _Rules(PermissionRuleset):
    """Anonymous: sessions, browse, read, subscriptions; a user: writes and calls as well."""

    _WRITE = frozenset(
        {
            ua.NodeId(ua.ObjectIds.WriteRequest_Encoding_DefaultBinary),
            ua.NodeId(ua.ObjectIds.CallRequest_Encoding_DefaultBinary),
        }
    )

    def check_validity(self, user, action_type_id, body):
        if user is None:
            return True
        if user.role == UserRole.Anonymous:
            return action_type_id not in self._WRITE
        return True


def self_signed_certificate(
    certificate, private_key, application_uri: str | None = None, *, client: bool = False
) -> bool:
    """Make a self-signed OPC UA application certificate and its key, where they are missing.

    asyncua's ``setup_self_signed_certificate``: an RSA 2048 key (PEM, readable by its owner
    only) and a certificate (DER) for a year, naming this machine's host name and the
    application's URI, as OPC UA applications check them. A pair that is there and valid for
    them is kept; a certificate no longer valid for them (expired, another host name) is made
    again for its key.

    Parameters
    ----------
    certificate, private_key : str or Path
        The certificate's file (``.der``) and the key's (``.pem``).
    application_uri : str, optional
        The application's URI: the server's (asyncua's, ``urn:freeopcua:python:server``) if
        None; :data:`drillsim.control.CLIENT_URI` for ``drillsim control``.
    client : bool
        A client's certificate rather than a server's (its extended key usage).

    Returns
    -------
    bool
        Whether a certificate was made (False: the one there was kept).

    Raises
    ------
    ValueError
        Only one of the two files is there: a key without its certificate, or the other way.

    Notes
    -----
    It runs asyncua's coroutine in an event loop of its own: call it outside one.
    """
    import socket

    from asyncua.crypto.cert_gen import setup_self_signed_certificate
    from cryptography.x509.oid import ExtendedKeyUsageOID

    cert, key = Path(certificate), Path(private_key)
    if cert.exists() != key.exists():
        there, missing = (cert, key) if cert.exists() else (key, cert)
        raise ValueError(
            f"{there} is there and {missing} is not: give both files of a pair, or two new "
            "names for a new pair"
        )
    before = cert.read_bytes() if cert.exists() else None
    if not key.exists():
        # the key written by us, readable by its owner only (asyncua would write it with the
        # process's umask, for others to read); the certificate is then made for it
        from asyncua.crypto.cert_gen import dump_private_key_as_pem, generate_private_key

        pem = dump_private_key_as_pem(generate_private_key())
        fd = os.open(key, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
        with os.fdopen(fd, "wb") as f:
            f.write(pem)
    uri = Server().get_application_uri() if application_uri is None else application_uri
    use = ExtendedKeyUsageOID.CLIENT_AUTH if client else ExtendedKeyUsageOID.SERVER_AUTH
    asyncio.run(
        setup_self_signed_certificate(
            key, cert, uri, socket.gethostname(), [use], {"commonName": f"drillsim {uri}"}
        )
    )
    return cert.read_bytes() != before


class RigServer:
    """A run served over OPC UA.

    Parameters
    ----------
    runner : Runner
        Its controller should be a :class:`NodeController` (made by :meth:`for_scenario`).
    url : str
        ``opc.tcp://127.0.0.1:4840`` by default.
    user, password : str
        The credentials writes and ``Advance`` need.
    clock : {"external", "wall"}
    realtime : float, optional
        Pace of the ``wall`` clock [x real time]; as fast as it goes if None.
    scenario_text : str
        The scenario as YAML (served in ``Simulation/Scenario``).
    session : LiveSession, optional
        A rig display's session drilling the same runner in its own thread (``wall`` clock):
        the server then publishes the readings it steps (at most :data:`PUBLISH_EVERY` apart)
        and hands its store writes to that thread.
    certificate, private_key : str or Path, optional
        The server's application certificate (DER or PEM) and its private key (PEM), both or
        neither. Given, the server offers ``Basic256Sha256`` with ``SignAndEncrypt`` only;
        without, the ``None`` policy only (messages and the password in clear).
    """

    def __init__(
        self,
        runner,
        url="opc.tcp://127.0.0.1:4840",
        *,
        user="driller",
        password,
        clock="external",
        realtime=None,
        scenario_text="",
        session=None,
        certificate=None,
        private_key=None,
    ):
        if (certificate is None) != (private_key is None):
            given = "certificate" if private_key is None else "private_key"
            raise ValueError(f"{given} was given alone: the server needs both or neither")
        for name, path in (("certificate", certificate), ("private_key", private_key)):
            if path is not None and not Path(path).is_file():
                raise FileNotFoundError(f"{name}: no such file, {path}")
        self.certificate = certificate
        self.private_key = private_key
        if clock not in ("external", "wall"):
            raise ValueError(f"clock must be 'external' or 'wall'; got {clock!r}")
        if session is not None and clock != "wall":
            raise ValueError("beside a display the clock is the display's: clock='wall'")
        self.session = session
        self.runner = runner
        self.url = url
        self.clock = clock
        if realtime is not None:  # a pace of 0, below or NaN would run unpaced without a word
            # (1e7: a thousand times faster than the loop can go, so a typo rather than a pace)
            realtime = as_scalar("realtime", realtime, lo=0.0, lo_open=True, hi=1e7)
        self.realtime = realtime
        self.scenario_text = scenario_text
        self.server = Server(user_manager=_Users(user, password))
        self.refused: list[str] = []
        self.steps = 0
        self._nodes: dict[str, ua.NodeId] = {}
        self._keys: dict[ua.NodeId, str] = {}  # the other way, for every write
        self._epoch = None
        self._sp_values: dict[str, object] = {}
        self._survey = None

    @classmethod
    def for_scenario(cls, scenario, store_dir, **kwargs) -> RigServer:
        """A server over a new run of ``scenario`` (recorded in ``store_dir``)."""
        from drillsim.runner import Runner, _dump_yaml
        from drillsim.scenario import load_scenario, scenario_yaml

        sc = load_scenario(scenario)
        text = (
            scenario_yaml(sc.name)
            if isinstance(scenario, str) and scenario == sc.name
            else _dump_yaml(sc)
        )
        runner = Runner(
            sc, NodeController(), store_dir, extra={"driller": "opcua"}, scenario_text=text
        )
        return cls(runner, scenario_text=text, **kwargs)

    # -- the address space -----------------------------------------------------------------------
    async def start(self) -> None:
        srv = self.server
        await init_server(srv)
        srv.set_endpoint(self.url)
        srv.set_server_name("drillsim rig")
        if self.certificate is not None:
            await srv.load_certificate(str(self.certificate))
            await srv.load_private_key(str(self.private_key))
            # encrypted only: a None endpoint beside it would let a client send the
            # password in clear
            policies = [ua.SecurityPolicyType.Basic256Sha256_SignAndEncrypt]
        else:
            policies = [ua.SecurityPolicyType.NoSecurity]
        srv.set_security_policy(policies, permission_ruleset=_Rules())
        srv.set_identity_tokens([ua.AnonymousIdentityToken, ua.UserNameIdentityToken])
        idx = await srv.register_namespace(NAMESPACE)
        self._idx = idx
        rig = await srv.nodes.objects.add_object(idx, "DrillingRig")
        folders = {}
        for name in ("Rig", "Bit", "Hole", "Mud", "SetPoints", "DrillerLimits", "Survey"):
            folders[name] = await rig.add_object(idx, name)
        folders["Alarms"] = await rig.add_object(idx, "Alarms")
        folders["Simulation"] = await rig.add_object(idx, "Simulation")
        for v in READINGS:
            await self._variable(
                folders[v.folder], v.name, math.nan, v.unit, v.unece, v.description
            )
        await self._variable(
            folders["Rig"], "RigState", 0, None, None, "rig-state code", ua.VariantType.Int32
        )
        await self._variable(folders["Rig"], "RigStateName", "", None, None, "rig state")
        await self._variable(
            folders["Rig"], "Clipped", [], None, None, "equipment limits hit", ua.VariantType.String
        )
        sp0 = self.runner.controller.setpoints
        for v in SETPOINTS:
            value = getattr(sp0, v.field)
            await self._variable(
                folders["SetPoints"],
                v.name,
                0.0 if value is None else float(value),
                v.unit,
                v.unece,
                v.description,
                writable=True,
            )
        for name, field in _BOOL_SETPOINTS.items():
            value = bool(getattr(sp0, field)) if field else sp0.block_speed is not None
            await self._variable(folders["SetPoints"], name, value, None, None, name, writable=True)
        for name, _lim, unit, code in LIMITS:
            await self._variable(
                folders["DrillerLimits"], name, 0.0, unit, code, f"{name} (0: none)", writable=True
            )
        sv = folders["Survey"]
        await self._variable(sv, "MeasuredDepth", math.nan, "m", "MTR", "latest survey MD")
        await self._variable(
            sv, "SurveyInclination", math.nan, "deg", "DD", "latest survey inclination"
        )
        await self._variable(sv, "SurveyAzimuth", math.nan, "deg", "DD", "latest survey azimuth")
        await self._variable(sv, "Accepted", False, None, None, "latest survey passed QC")
        for name in ("StepMD", "StepInclination", "StepAzimuth"):
            await self._variable(
                sv, name, [], None, None, "stations taken at the last step", ua.VariantType.Double
            )
        await self._variable(sv, "StepAccepted", [], None, None, "their QC", ua.VariantType.Boolean)
        await self._variable(folders["Alarms"], "LastEvent", "", None, None, "the last event")
        await self._variable(
            folders["Alarms"], "EventCount", 0, None, None, "events so far", ua.VariantType.UInt32
        )
        sim = folders["Simulation"]
        await self._variable(sim, "Time", 0.0, "s", "SEC", "simulated time")
        await self._variable(sim, "Step", 0, None, None, "steps so far", ua.VariantType.UInt64)
        await self._variable(sim, "Done", False, None, None, "TD or the time limit reached")
        await self._variable(sim, "Clock", self.clock, None, None, "external (lock-step) or wall")
        await self._variable(sim, "Scenario", self.scenario_text, None, None, "the scenario (YAML)")
        await self._variable(sim, "Summary", "", None, None, "the run's summary (JSON, at the end)")
        await sim.add_method(
            idx,
            "Advance",
            self._advance,
            [ua.VariantType.UInt32],
            [ua.VariantType.Double, ua.VariantType.Boolean],
        )
        # the writes of the setpoints and limits are checked here before they are taken
        service = srv.iserver.attribute_service
        self._write_through = service.write
        service.write = self._checked_write
        self._events = 0
        self._last_event = ""
        if self.session is None:
            m = self.runner.start()
        else:  # the display's thread started the run and steps it
            self.session.wait_started()
            m = self.runner.measurements
        from drillsim.store import RunStore

        store = RunStore(self.runner.store.folder, create=False)  # this thread's own reader
        try:
            started = store.run(self.runner.writer.run_id)["started_utc"]
        finally:
            store.close()
        self._epoch = datetime.fromisoformat(started.replace("Z", "+00:00"))
        self.runner.observe_events(self._on_event)
        await self._publish(m)
        await srv.start()
        if self.session is not None:
            self._loop = asyncio.get_running_loop()
            self._published = 0.0
            self.runner.observe(self._on_frame)
        elif self.clock == "wall":
            self._task = asyncio.create_task(self._wall())

    async def _variable(
        self, parent, name, value, unit, code, description, vtype=None, writable=False
    ):
        idx = self._idx
        if vtype is None:
            node = await parent.add_variable(idx, name, value)
        else:
            node = await parent.add_variable(idx, name, ua.Variant(value, vtype))
        await node.set_writable(writable)
        if unit is not None:
            await node.add_property(idx, "EngineeringUnits", _eu(unit, code))
        await node.write_attribute(
            ua.AttributeIds.Description, ua.DataValue(ua.Variant(ua.LocalizedText(description)))
        )
        key = f"{(await parent.read_browse_name()).Name}/{name}"
        self._nodes[key] = node.nodeid
        self._keys[node.nodeid] = key
        return node

    async def stop(self) -> None:
        task = getattr(self, "_task", None)
        if task is not None:
            task.cancel()
        if self.session is None and self.runner.summary is None and self.runner.writer is not None:
            self.runner.finish("finished" if self.runner.done else "stopped")
        # asyncua's server clock writes CurrentTime once a second, and its stop waits for the
        # clock's next tick, up to a second. Cancelled here and handed back as none, the server
        # stops at once; an asyncua without the attribute waits for the tick as before
        internal = self.server.iserver
        clock = getattr(internal, "time_task", None)
        if clock is not None:
            clock.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await clock
            internal.time_task = None
        try:
            await self.server.stop()
        finally:
            # the shelf is closed even when asyncua's own stop fails (a transport already gone)
            close_address_space(self.server)

    def _on_frame(self, frame) -> None:
        """Beside a display (its thread): publish the readings, at most every
        :data:`PUBLISH_EVERY` of wall time (and every survey)."""
        now = time.perf_counter()
        if (
            frame.measurements.surveys
            or now - self._published >= PUBLISH_EVERY
            or (frame.measurements.done)
        ):
            self._published = now
            asyncio.run_coroutine_threadsafe(self._publish(frame.measurements), self._loop)

    def _log(self, t: float, msg: str) -> None:
        """A refusal into the store, from the thread that writes it."""
        if self.session is None:
            self.runner.record_event(t, "opcua", msg)
        else:
            self.session.call_soon(lambda: self.runner.record_event(t, "opcua", msg))

    # -- writes ------------------------------------------------------------------------------
    async def _checked_write(self, params: ua.WriteParameters, user=None):
        keep, results = [], {}
        for i, wv in enumerate(params.NodesToWrite):
            key = self._keys.get(wv.NodeId)
            if key is not None and wv.AttributeId == ua.AttributeIds.Value:
                checked = self._check(key, wv.Value.Value)
                if checked is not None:
                    code, reason = checked
                    who = getattr(user, "name", None) or "anonymous"
                    msg = f"refused write of {key} = {wv.Value.Value.Value!r} by {who}: {reason}"
                    self.refused.append(msg)
                    self._log(self.runner.simulator.t, msg)
                    results[i] = ua.StatusCode(code)
                    continue
            keep.append((i, wv))
        out = []
        if keep:
            sub = ua.WriteParameters()
            sub.NodesToWrite = [wv for _, wv in keep]
            out = (
                await self._write_through(sub, user=user)
                if user is not None
                else await self._write_through(sub)
            )
        for (i, wv), status in zip(keep, out, strict=True):
            results[i] = status
            key = self._keys.get(wv.NodeId)
            if key is not None and status.is_good():
                self._take(key, wv.Value.Value.Value)
        return [results[i] for i in range(len(params.NodesToWrite))]

    def _check(self, key: str, variant):
        """None for a good write, else ``(status code, reason)``."""
        folder, name = key.split("/", 1)
        value = variant.Value if variant is not None else None
        mismatch = ua.StatusCodes.BadTypeMismatch
        out_of_range = ua.StatusCodes.BadOutOfRange
        if folder == "SetPoints":
            field = next((v.field for v in SETPOINTS if v.name == name), None)
            if field is not None:
                if isinstance(value, bool) or not isinstance(value, (int, float)):
                    return mismatch, f"{name} takes a Double, got {type(value).__name__}"
                try:
                    self.runner.controller.setpoints.replace(**{field: float(value)})
                except SetpointError as exc:
                    return out_of_range, str(exc)
                return None
            if name in _BOOL_SETPOINTS and not isinstance(value, bool):
                return mismatch, f"{name} takes a Boolean, got {type(value).__name__}"
            return None
        if folder == "DrillerLimits":
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                return mismatch, f"{name} takes a Double, got {type(value).__name__}"
            if not math.isfinite(value) or value < 0:
                return out_of_range, f"{name} must be a finite number >= 0 (0: none), got {value!r}"
            lim = next(lim for n, lim, _, _ in LIMITS if n == name)
            if value > 0:
                try:
                    Setpoints().replace(**{SETPOINT_LIMITS[lim]: float(value)})
                except SetpointError as exc:
                    return out_of_range, str(exc)
            return None
        return ua.StatusCodes.BadNotWritable, "read-only"

    def _take(self, key: str, value) -> None:
        folder, name = key.split("/", 1)
        ctl = self.runner.controller
        if folder == "SetPoints":
            self._sp_values[name] = value
            sp = ctl.setpoints
            field = next((v.field for v in SETPOINTS if v.name == name), None)
            if field == "block_speed":
                if sp.block_speed is not None:
                    ctl.setpoints = sp.replace(block_speed=float(value))
            elif field is not None:
                ctl.setpoints = sp.replace(**{field: float(value)})
            elif name == "HookVelocityControl":
                v = float(self._sp_values.get("HookVelocity", 0.0)) if value else None
                ctl.setpoints = sp.replace(block_speed=v)
            else:
                ctl.setpoints = sp.replace(**{_BOOL_SETPOINTS[name]: bool(value)})
        elif folder == "DrillerLimits":
            lim = next(lim for n, lim, _, _ in LIMITS if n == name)
            self.runner.set_limits(**{lim: float(value) if value > 0 else None})

    # -- the clock ---------------------------------------------------------------------------
    async def _advance(self, parent, steps):
        n = int(steps.Value) if isinstance(steps, ua.Variant) else int(steps)
        if self.clock != "external":
            raise ua.UaStatusCodeError(ua.StatusCodes.BadInvalidState)
        if n < 1 or n > 100_000:
            raise ua.UaStatusCodeError(ua.StatusCodes.BadOutOfRange)
        m = self.runner.measurements
        for _ in range(n):
            if self.runner.done:
                break
            frame = self.runner.step()
            m = frame.measurements
            self.steps += 1
        if self.runner.done and self.runner.summary is None:
            self.runner.finish("finished")
        await self._publish(m)
        return [
            ua.Variant(float(m.time), ua.VariantType.Double),
            ua.Variant(bool(m.done), ua.VariantType.Boolean),
        ]

    async def _wall(self) -> None:
        r = self.runner
        wall0, t0 = time.perf_counter(), r.simulator.t
        while not r.done:
            if self.realtime:
                ahead = (r.simulator.t - t0) / self.realtime - (time.perf_counter() - wall0)
                if ahead > 0:
                    await asyncio.sleep(min(ahead, 0.5))
                    continue
            frame = r.step()
            self.steps += 1
            await self._publish(frame.measurements)
            if not self.realtime:
                await asyncio.sleep(0)
        if r.summary is None:
            r.finish("finished")
        await self._publish(r.measurements)

    # -- publishing --------------------------------------------------------------------------
    def _on_event(self, t, kind, message) -> None:
        self._events += 1
        self._last_event = f"{t:.0f} s {kind}: {message}"

    async def _set(self, key, variant, stamp):
        dv = ua.DataValue(
            variant, StatusCode=ua.StatusCode(ua.StatusCodes.Good), SourceTimestamp=stamp
        )
        await self.server.write_attribute_value(self._nodes[key], dv)

    async def _publish(self, m: Measurements) -> None:
        stamp = self._epoch + timedelta(seconds=float(m.time))
        D = ua.VariantType.Double
        for v in READINGS:
            await self._set(
                f"{v.folder}/{v.name}", ua.Variant(float(getattr(m, v.field)), D), stamp
            )
        await self._set("Rig/RigState", ua.Variant(int(m.rig_state), ua.VariantType.Int32), stamp)
        await self._set(
            "Rig/RigStateName",
            ua.Variant(RigState(m.rig_state).name.lower(), ua.VariantType.String),
            stamp,
        )
        await self._set("Rig/Clipped", ua.Variant(list(m.clipped), ua.VariantType.String), stamp)
        st = list(m.surveys)
        await self._set("Survey/StepMD", ua.Variant([float(s[0]) for s in st], D), stamp)
        await self._set("Survey/StepInclination", ua.Variant([float(s[1]) for s in st], D), stamp)
        await self._set("Survey/StepAzimuth", ua.Variant([float(s[2]) for s in st], D), stamp)
        await self._set(
            "Survey/StepAccepted",
            ua.Variant([bool(s[3]) for s in st], ua.VariantType.Boolean),
            stamp,
        )
        if st:
            md, inc, azi, ok = st[-1][:4]
            await self._set("Survey/MeasuredDepth", ua.Variant(float(md), D), stamp)
            await self._set("Survey/SurveyInclination", ua.Variant(float(inc), D), stamp)
            await self._set("Survey/SurveyAzimuth", ua.Variant(float(azi), D), stamp)
            await self._set("Survey/Accepted", ua.Variant(bool(ok), ua.VariantType.Boolean), stamp)
        await self._set("Alarms/EventCount", ua.Variant(self._events, ua.VariantType.UInt32), stamp)
        if self._events:
            await self._set(
                "Alarms/LastEvent", ua.Variant(self._last_event, ua.VariantType.String), stamp
            )
        await self._set("Simulation/Time", ua.Variant(float(m.time), D), stamp)
        await self._set("Simulation/Step", ua.Variant(self.steps, ua.VariantType.UInt64), stamp)
        await self._set("Simulation/Done", ua.Variant(bool(m.done), ua.VariantType.Boolean), stamp)
        if self.runner.summary is not None:
            await self._set(
                "Simulation/Summary",
                ua.Variant(json.dumps(self.runner.summary), ua.VariantType.String),
                stamp,
            )
