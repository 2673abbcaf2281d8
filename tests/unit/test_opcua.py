"""The rig over OPC UA (asyncua): the address space browsed, the lock-step clock, the
security and the refusals. The full well through a server in another process is in
tests/validation/test_opcua_lockstep.py (slow)."""

import asyncio
import math
import os
import socket
import time

import numpy as np
import pytest

asyncua = pytest.importorskip("asyncua", reason="the OPC UA server needs the 'opcua' extra")

from asyncua import Client, ua  # noqa: E402

from drillsim.control import browse, drive  # noqa: E402
from drillsim.opcua import READINGS, RigServer  # noqa: E402
from drillsim.runner import make_runner  # noqa: E402
from drillsim.store import RunStore  # noqa: E402

PASSWORD = "test-password-1"


def _port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _run(coro):
    return asyncio.run(coro)


async def _served(tmp_path, body):
    url = f"opc.tcp://127.0.0.1:{_port()}"
    rig = RigServer.for_scenario("short", tmp_path, url=url, password=PASSWORD)
    await rig.start()
    try:
        return await body(rig, url)
    finally:
        await rig.stop()


def test_the_address_space_is_browsed_with_units(tmp_path):
    async def body(rig, url):
        async with Client(url) as c:  # anonymous
            nodes = await browse(c)
            for v in READINGS:
                node = nodes[f"{v.folder}/{v.name}"]
                eu = await (
                    await node.get_child(f"{node.nodeid.NamespaceIndex}:EngineeringUnits")
                ).read_value()
                assert eu.DisplayName.Text == v.unit
                dv = await node.read_data_value()
                assert dv.StatusCode.is_good() and dv.SourceTimestamp is not None
            for key in (
                "SetPoints/WOB",
                "SetPoints/OnBottom",
                "Simulation/Scenario",
                "Alarms/LastEvent",
            ):
                assert key in nodes, key
            assert "name: short" in await nodes["Simulation/Scenario"].read_value()
            return True

    assert _run(_served(tmp_path, body))


def test_a_stopped_server_has_closed_the_shelf_it_read_its_address_space_from(tmp_path):
    # asyncua never closes it: left to the garbage collector, on Python 3.13 (sqlite shelves)
    # its close fails from any other thread and the connection is reported unclosed
    from drillsim.opcua import address_space_shelf

    shelves = []

    async def body(rig, url):
        shelves.append(address_space_shelf(rig.server))
        if shelves[0] is not None:
            assert shelves[0]["i=2253"] is not None  # open and read while the server runs

    _run(_served(tmp_path, body))
    if shelves[0] is None:
        pytest.skip("no shelf of the address space on this machine (its cache folder unusable)")
    with pytest.raises(ValueError, match="closed shelf"):
        shelves[0]["i=2253"]


def test_the_shelf_is_closed_when_the_servers_own_stop_fails(tmp_path, monkeypatch):
    # asyncua's stop can raise (a transport already closed under it); the error reaches the
    # caller and the shelf is closed all the same, not left to the garbage collector
    from drillsim.opcua import address_space_shelf

    shelves = []

    async def body(rig, url):
        shelves.append(address_space_shelf(rig.server))
        real_stop = rig.server.stop

        async def failing_stop():
            await real_stop()
            raise RuntimeError("transport gone")

        monkeypatch.setattr(rig.server, "stop", failing_stop)

    with pytest.raises(RuntimeError, match="transport gone"):
        _run(_served(tmp_path, body))
    if shelves[0] is None:
        pytest.skip("no shelf of the address space on this machine (its cache folder unusable)")
    with pytest.raises(ValueError, match="closed shelf"):
        shelves[0]["i=2253"]


def test_anonymous_clients_read_but_cannot_write_or_advance(tmp_path):
    async def body(rig, url):
        async with Client(url) as c:
            nodes = await browse(c)
            with pytest.raises(ua.UaStatusCodeError, match="BadUserAccessDenied"):
                await nodes["SetPoints/WOB"].write_value(ua.Variant(50e3, ua.VariantType.Double))
            sim = await nodes["Simulation/Time"].get_parent()
            adv = await sim.get_child(f"{sim.nodeid.NamespaceIndex}:Advance")
            with pytest.raises(ua.UaStatusCodeError, match="BadUserAccessDenied"):
                await sim.call_method(adv, ua.Variant(1, ua.VariantType.UInt32))
        assert rig.runner.controller.setpoints.wob == 0.0
        for user, password in (("driller", "wrong"), ("other", PASSWORD), ("driller", "")):
            bad = Client(url)
            bad.set_user(user)
            bad.set_password(password)
            with pytest.raises(ua.UaError):
                async with bad:
                    pass
        return True

    assert _run(_served(tmp_path, body))


def test_bad_writes_are_refused_with_a_reason_and_logged(tmp_path):
    async def body(rig, url):
        c = Client(url)
        c.set_user("driller")
        c.set_password(PASSWORD)
        async with c:
            nodes = await browse(c)
            wob = nodes["SetPoints/WOB"]
            await wob.write_value(ua.Variant(80e3, ua.VariantType.Double))  # accepted
            assert rig.runner.controller.setpoints.wob == 80e3
            for bad in (-5.0, 3.0e6, math.nan):
                with pytest.raises(ua.UaStatusCodeError, match="BadOutOfRange"):
                    await wob.write_value(ua.Variant(bad, ua.VariantType.Double))
            with pytest.raises(ua.UaStatusCodeError, match="BadTypeMismatch"):
                await wob.write_value(ua.Variant("lots", ua.VariantType.String))
            with pytest.raises(ua.UaStatusCodeError, match="BadOutOfRange"):
                await nodes["DrillerLimits/WOBMax"].write_value(
                    ua.Variant(-1.0, ua.VariantType.Double)
                )
            assert rig.runner.controller.setpoints.wob == 80e3  # nothing changed
            sim = await nodes["Simulation/Time"].get_parent()
            adv = await sim.get_child(f"{sim.nodeid.NamespaceIndex}:Advance")
            t0 = await nodes["Simulation/Time"].read_value()
            t, done = await sim.call_method(adv, ua.Variant(5, ua.VariantType.UInt32))
            assert t == t0 + 5.0 and done is False  # five steps of 1 s: the run goes on
        return rig.refused

    refused = _run(_served(tmp_path, body))
    assert len(refused) == 5  # three out of range or NaN, one of the wrong type, one limit
    assert any("not a number" in r for r in refused)
    rs = RunStore(tmp_path, create=False)
    try:
        logged = [m for _, k, m in rs.events(1) if k == "opcua"]
    finally:
        rs.close()
    assert len(logged) == 5 and all(
        "refused write of SetPoints/WOB" in m or "WOBMax" in m for m in logged
    )


def test_lock_step_through_the_interface_equals_the_run_in_process(tmp_path, caplog):
    steps = 400
    caplog.set_level("WARNING", logger="asyncua")

    async def body(rig, url):
        await drive(url, "auto", password=PASSWORD, max_steps=steps)
        return rig.runner.simulator

    sim = _run(_served(tmp_path / "ua", body))
    ref = make_runner("short", tmp_path / "ref")  # the same driller in process
    ref.start()
    for _ in range(steps):
        ref.step()
    assert sim.t == ref.simulator.t
    # bit for bit: the same readings give the same setpoints give the same well
    assert sim.hole_depth == ref.simulator.hole_depth
    assert sim.bit_depth == ref.simulator.bit_depth
    np.testing.assert_array_equal(sim.truth["wob"], ref.simulator.truth["wob"])
    ref.finish()
    # the client asks the session the server grants: no warning that it got less
    assert not [r for r in caplog.records if "session timeout" in r.getMessage()]


def test_the_wall_clock_steps_by_itself(tmp_path):
    async def body(rig, url):
        async with Client(url) as c:
            nodes = await browse(c)
            t0 = await nodes["Simulation/Time"].read_value()
            await asyncio.sleep(0.5)
            t1 = await nodes["Simulation/Time"].read_value()
            assert await nodes["Simulation/Clock"].read_value() == "wall"
        return t0, t1

    async def served():
        url = f"opc.tcp://127.0.0.1:{_port()}"
        rig = RigServer.for_scenario(
            "short", tmp_path, url=url, password=PASSWORD, clock="wall", realtime=200.0
        )
        await rig.start()
        try:
            return await body(rig, url)
        finally:
            await rig.stop()

    t0, t1 = _run(served())
    # 0.5 s of wall clock at 200x: about 100 simulated seconds (the loop's own pace aside)
    assert 20.0 < t1 - t0 < 150.0


def test_beside_the_display_in_another_process(tmp_path, serve_process):
    import json
    import time
    import urllib.request

    url = f"opc.tcp://127.0.0.1:{_port()}"
    said = serve_process(
        [
            "short",
            "--opcua",
            url,
            "--clock",
            "wall",
            "--realtime",
            300,
            "--port",
            0,
            "--token",
            "display-token",
            "--opcua-password",
            PASSWORD,
            "--store",
            tmp_path,
        ],
        r"OPC UA: opc\.tcp://\S+ .*password (\S+)\s*$",
    )
    # the password whole on the line that gives it, whatever the width rich takes for a pipe
    assert said.group(1) == PASSWORD
    web = serve_process.expect(r"viewers:\s+(http://\S+)").group(1)

    async def client():
        c = Client(url)
        c.set_user("driller")
        c.set_password(PASSWORD)
        async with c:
            nodes = await browse(c)
            a = await nodes["Hole/HoleDepth"].read_value()
            await nodes["SetPoints/OnBottom"].write_value(True)
            with pytest.raises(ua.UaStatusCodeError, match="BadOutOfRange"):
                await nodes["SetPoints/SurfaceRPM"].write_value(
                    ua.Variant(math.nan, ua.VariantType.Double)
                )
            t_a = await nodes["Simulation/Time"].read_value()
            await asyncio.sleep(0.5)
            return a, t_a, await nodes["Simulation/Time"].read_value()

    depth, t_a, t_b = _run(client())
    assert t_b > t_a  # the display's thread drills, the server publishes
    with urllib.request.urlopen(web + "api/state", timeout=10) as r:
        state = json.loads(r.read())
    assert state["run"]["state"] == "running"
    assert state["run"]["hole_depth"] >= depth - 1e-6
    rs = None
    t0 = time.perf_counter()
    while True:  # the refusal reaches the store through the display's thread
        rs = RunStore(tmp_path, create=False)
        try:
            logged = [m for _, k, m in rs.events(1) if k == "opcua"]
        finally:
            rs.close()
        if logged:
            break
        assert time.perf_counter() - t0 < 10
        time.sleep(0.2)
    assert "SurfaceRPM" in logged[0] and "not a number" in logged[0]


def test_paused_beside_the_display_stays_paused(tmp_path, serve_process):
    # --paused was once dropped on the way to the OPC UA server's display: the run drilled
    import json
    import time
    import urllib.request

    web = serve_process(
        [
            "short",
            "--opcua",
            f"opc.tcp://127.0.0.1:{_port()}",
            "--clock",
            "wall",
            "--max-speed",
            "--paused",
            "--port",
            0,
            "--opcua-password",
            PASSWORD,
            "--store",
            tmp_path,
        ],
        r"viewers:\s+(http://\S+)",
    ).group(1)
    time.sleep(1.0)  # at full speed a running well would be hours on by now
    with urllib.request.urlopen(web + "api/state", timeout=10) as r:
        state = json.loads(r.read())
    assert state["run"]["paused"] is True
    assert state["t"] < 10.0


# -- the standard address space from its shelf --------------------------------------------------


async def _standard_names(server) -> list:
    """Browse names two levels under the standard Server object, as sorted paths."""
    out = []

    async def walk(node, path, left):
        for child in await node.get_children():
            name = f"{path}/{(await child.read_browse_name()).Name}"
            out.append(name)
            if left > 1:
                await walk(child, name, left - 1)

    await walk(server.get_node(ua.NodeId(ua.ObjectIds.Server)), "", 2)
    return sorted(out)


def test_two_servers_making_the_shelf_at_once_both_read_it_and_a_third_reuses_it(tmp_path):
    # two servers starting at once on a machine without the shelf (a display beside a rig
    # server): in one process the second waits for the first's shelf and reads it (two
    # processes would each build one, and the first moved into place would stand)
    from asyncua import Server

    from drillsim.opcua import close_address_space, init_server

    cache = tmp_path / "cache"
    # what a process killed while building a shelf two hours ago left: removed; one that
    # another process is building now: left alone
    stale, building = tmp_path / ".build-stale", tmp_path / ".build-now"
    for folder in (stale, building):
        folder.mkdir()
        (folder / "aspace.dat").write_bytes(b"half")
    os.utime(stale, (time.time() - 7200.0,) * 2)

    async def both():
        a, b = Server(), Server()
        await asyncio.gather(init_server(a, cache=cache), init_server(b, cache=cache))
        names = [await _standard_names(s) for s in (a, b)]
        for s in (a, b):
            close_address_space(s)
        return names

    def shelf_files():
        # the shelf's files and their times; sqlite's shared-memory index, where shelves are
        # sqlite files (Python 3.13 on), is written by every reader and is left out
        kept = [p for p in cache.iterdir() if not p.name.endswith("-shm")]
        return {p.name: p.stat().st_mtime_ns for p in kept}

    first, second = _run(both())
    files = shelf_files()
    assert "aspace" in files  # what asyncua looks for
    builds = [p.name for p in tmp_path.iterdir() if p.name.startswith(".build-")]
    assert builds == [".build-now"]  # its own cleaned up, the stale one removed

    async def third():
        srv = Server()
        await init_server(srv, cache=cache)
        names = await _standard_names(srv)
        close_address_space(srv)
        return names

    assert _run(third()) == first == second and len(first) > 50
    # read, not made again
    assert shelf_files() == files


def test_without_a_usable_shelf_the_server_builds_the_same_space_itself(tmp_path):
    from asyncua import Server

    from drillsim.opcua import close_address_space, init_server

    async def names(cache):
        srv = Server()
        await init_server(srv, cache=cache)
        out = await _standard_names(srv)
        close_address_space(srv)
        return out

    from_shelf = _run(names(None))  # the user's cache: made once, then read
    # a file where the cache folder would be: no shelf can be made; asyncua builds the space,
    # the same as the one read from the shelf
    blocked = tmp_path / "blocked"
    blocked.write_text("not a folder")
    assert _run(names(blocked / "shelf")) == from_shelf
    assert blocked.read_text() == "not a folder"
    # a shelf whose files are garbage: not used, left as it is, the folder named
    broken = tmp_path / "broken"
    broken.mkdir()
    for name in ("aspace", "aspace.dat", "aspace.dir"):
        (broken / name).write_bytes(b"\x00garbage")
    with pytest.warns(RuntimeWarning, match="does not read back.*remove the folder"):
        assert _run(names(broken)) == from_shelf
    assert (broken / "aspace.dat").read_bytes() == b"\x00garbage"


# -- an encrypting server ------------------------------------------------------------------------


@pytest.fixture(scope="module")
def certificates(tmp_path_factory):
    """A server's and a client's self-signed pair, made once (an RSA key each)."""
    from drillsim.control import CLIENT_URI
    from drillsim.opcua import self_signed_certificate

    folder = tmp_path_factory.mktemp("certificates")
    pairs = {
        "server": (folder / "server.der", folder / "server-key.pem"),
        "client": (folder / "client.der", folder / "client-key.pem"),
    }
    assert self_signed_certificate(*pairs["server"])
    assert self_signed_certificate(*pairs["client"], CLIENT_URI, client=True)
    return pairs


def test_an_encrypting_server_takes_encrypted_sessions_only(tmp_path, certificates, caplog):
    from asyncua.crypto.security_policies import SecurityPolicyBasic256Sha256

    caplog.set_level("WARNING", logger="asyncua")
    cert, key = certificates["server"]
    client_cert, client_key = certificates["client"]
    url = f"opc.tcp://127.0.0.1:{_port()}"
    rig = RigServer.for_scenario(
        "short", tmp_path, url=url, password=PASSWORD, certificate=cert, private_key=key
    )

    async def body():
        await rig.start()
        try:
            # what it offers: Basic256Sha256, signed and encrypted, and nothing in clear
            endpoints = await Client(url).connect_and_get_server_endpoints()
            assert {(e.SecurityPolicyUri, e.SecurityMode) for e in endpoints} == {
                (SecurityPolicyBasic256Sha256.URI, ua.MessageSecurityMode.SignAndEncrypt)
            }
            # a client without a certificate finds no endpoint it can use
            with pytest.raises(ua.UaError):
                plain = Client(url)
                plain.set_user("driller")
                plain.set_password(PASSWORD)
                async with plain:
                    pass
            # the built-in driller with its own pair, pinning the server's certificate
            t0 = rig.runner.simulator.t
            await drive(
                url,
                "auto",
                password=PASSWORD,
                max_steps=20,
                certificate=client_cert,
                private_key=client_key,
                server_certificate=cert,
            )
            return rig.runner.simulator.t - t0
        finally:
            await rig.stop()

    assert _run(body()) == 20.0  # twenty steps of 1 s, each through the encrypted session
    # the certificates name what OPC UA applications check: no warning about them
    assert not [r for r in caplog.records if "certificate" in r.getMessage()], caplog.text


def test_a_certificate_is_made_once_kept_and_never_half(tmp_path, certificates):
    from drillsim.opcua import self_signed_certificate

    cert, key = certificates["server"]
    if os.name == "posix":  # a private key is its owner's to read
        assert key.stat().st_mode & 0o077 == 0, oct(key.stat().st_mode)
    before = cert.read_bytes()
    assert not self_signed_certificate(cert, key)  # valid: kept as it is
    assert cert.read_bytes() == before
    lone = tmp_path / "lone.der"
    lone.write_bytes(before)
    with pytest.raises(ValueError, match=r"lone-key\.pem is not"):
        self_signed_certificate(lone, tmp_path / "lone-key.pem")
    with pytest.raises(ValueError, match="certificate was given alone"):
        RigServer.for_scenario("short", tmp_path / "a", password=PASSWORD, certificate=cert)
    with pytest.raises(FileNotFoundError, match="private_key: no such file"):
        RigServer.for_scenario(
            "short",
            tmp_path / "b",
            password=PASSWORD,
            certificate=cert,
            private_key=tmp_path / "none.pem",
        )
