"""The built-in drillers as an outside OPC UA client: ``drillsim control opc.tcp://...``.

:func:`drive` connects to any server with drillsim's address space (:mod:`drillsim.opcua`),
finds the nodes by browsing ``Objects/DrillingRig`` (no node ids are assumed), reads the
scenario the server offers, and drills with the automated or the roadmap driller on this
side of the wire: read the readings, compute the setpoints, write them, call
``Simulation/Advance(1)`` -- lock-step, one step per call. It uses only what the interface
offers, so it is also a worked example of an outside controller.
"""

from __future__ import annotations

import json

from asyncua import Client, ua

from drillsim.interface import Measurements, RigState

__all__ = ["CLIENT_URI", "browse", "drive"]

#: The client's application URI, named in its certificate when the session is encrypted.
CLIENT_URI = "urn:drillsim:control"

# the Measurements fields by node (folder/name), the order of one read request
_FIELDS = {
    "Rig/HookLoad": "hookload",
    "Rig/HookPosition": "block_position",
    "Rig/SurfaceRPM": "surface_rpm",
    "Rig/SurfaceTorque": "surface_torque",
    "Mud/SPP": "spp",
    "Mud/FlowRateIn": "flow_in",
    "Mud/FlowRateOut": "flow_out",
    "Bit/BitDepth": "bit_depth",
    "Bit/WOB": "wob",
    "Bit/ROP": "rop",
    "Bit/DownholeRPM": "mwd_bit_rpm",
    "Hole/HoleDepth": "hole_depth",
    "Hole/MWDDepth": "mwd_depth",
    "Hole/Inclination": "mwd_inc",
    "Hole/Azimuth": "mwd_azi",
    "Hole/Toolface": "mwd_toolface",
}
_EXTRA = (
    "Simulation/Time",
    "Rig/RigState",
    "Rig/Clipped",
    "Survey/StepMD",
    "Survey/StepInclination",
    "Survey/StepAzimuth",
    "Survey/StepAccepted",
    "Simulation/Done",
)
_SP = (
    ("SetPoints/WOB", "wob"),
    ("SetPoints/SurfaceRPM", "rpm"),
    ("SetPoints/FlowRateIn", "flow_rate"),
    ("SetPoints/ROPLimit", "rop_max"),
    ("SetPoints/Toolface", "toolface"),
    ("SetPoints/SteeringRatio", "steering_ratio"),
    ("SetPoints/SoftTorque", "soft_torque"),
    ("SetPoints/OnBottom", "on_bottom"),
    ("SetPoints/HookVelocity", "block_speed"),
    ("SetPoints/HookVelocityControl", None),
)


async def browse(client: Client) -> dict:
    """``{"Folder/Name": node}`` of the rig's address space, found by browse names."""
    objects = client.nodes.objects
    rig = None
    for child in await objects.get_children():
        if (await child.read_browse_name()).Name == "DrillingRig":
            rig = child
            break
    if rig is None:
        raise LookupError("no DrillingRig object under Objects: not a drillsim rig server")
    nodes = {}
    for folder in await rig.get_children():
        fname = (await folder.read_browse_name()).Name
        for node in await folder.get_children():
            nodes[f"{fname}/{(await node.read_browse_name()).Name}"] = node
    return nodes


async def _read(client, nodes, order) -> Measurements:
    values = await client.read_values([nodes[k] for k in order])
    v = dict(zip(order, values, strict=True))
    md, inc, azi, ok = (
        v["Survey/StepMD"] or [],
        v["Survey/StepInclination"] or [],
        v["Survey/StepAzimuth"] or [],
        v["Survey/StepAccepted"] or [],
    )
    return Measurements(
        time=float(v["Simulation/Time"]),
        rig_state=RigState(int(v["Rig/RigState"])),
        **{f: float(v[k]) for k, f in _FIELDS.items()},
        surveys=[(a, b, c, bool(d)) for a, b, c, d in zip(md, inc, azi, ok, strict=True)],
        clipped=tuple(v["Rig/Clipped"] or ()),
        done=bool(v["Simulation/Done"]),
    )


async def drive(
    url: str,
    driller: str = "auto",
    *,
    user: str = "driller",
    password: str | None = None,
    steering: str = "auto",
    progress=None,
    max_steps: int | None = None,
    certificate=None,
    private_key=None,
    server_certificate=None,
) -> dict:
    """Drill the server's well with a built-in driller through OPC UA; the run's summary.

    Parameters
    ----------
    url : str
        ``opc.tcp://HOST:PORT``.
    driller : {"auto", "roadmap"}
    user, password : str
        The server's write credentials.
    steering : str
        As for :class:`~drillsim.automation.AutoDriller`.
    progress : callable, optional
        ``progress(measurements)`` after each step.
    max_steps : int, optional
        Stop after this many steps (the summary is then ``{}``).
    certificate, private_key : str or Path, optional
        The client's application certificate and key, naming :data:`CLIENT_URI`
        (:func:`drillsim.opcua.self_signed_certificate` makes a pair): given, the session
        is signed and encrypted (``Basic256Sha256``, ``SignAndEncrypt``), the password with it.
    server_certificate : str or Path, optional
        The server's certificate, to accept that one only; the certificate the server
        offers if None (encrypted, not authenticated).
    """
    import yaml

    from drillsim.automation import AutoDriller, RoadmapDriller
    from drillsim.scenario import load_scenario

    if driller not in ("auto", "roadmap"):
        raise ValueError(f"driller must be 'auto' or 'roadmap'; got {driller!r}")
    if (certificate is None) != (private_key is None):
        raise ValueError("certificate and private_key go together: give both or neither")
    client = Client(url)
    # 10 min without a request ends the session: what asyncua's and most servers grant at
    # most (asyncua asks an hour, and warns when it is given less); a lock-step client
    # makes a request every step
    client.session_timeout = 600_000  # [ms]
    if certificate is not None:
        from asyncua.crypto.security_policies import SecurityPolicyBasic256Sha256

        client.application_uri = CLIENT_URI  # the URI its certificate names
        await client.set_security(
            SecurityPolicyBasic256Sha256,
            str(certificate),
            str(private_key),
            server_certificate=None if server_certificate is None else str(server_certificate),
            mode=ua.MessageSecurityMode.SignAndEncrypt,
        )
    if password is not None:
        client.set_user(user)
        client.set_password(password)
    async with client:
        nodes = await browse(client)
        sc = load_scenario(yaml.safe_load(await nodes["Simulation/Scenario"].read_value()))
        ctl = (
            AutoDriller(sc, steering=steering)
            if driller == "auto"
            else RoadmapDriller(sc, steering=steering)
        )
        order = (*_FIELDS, *_EXTRA)
        sp_nodes = [nodes[k] for k, _ in _SP]
        sim = nodes["Simulation/Time"].nodeid  # the method's object is Simulation
        sim_obj = await nodes["Simulation/Time"].get_parent()
        advance = await sim_obj.get_child(f"{sim.NamespaceIndex}:Advance")
        m = await _read(client, nodes, order)
        ctl.reset(m)
        n = 0
        while not m.done and (max_steps is None or n < max_steps):
            sp = ctl.step(m)
            values = []
            for _, field in _SP:
                if field is None:
                    values.append(ua.Variant(sp.block_speed is not None, ua.VariantType.Boolean))
                elif field in ("soft_torque", "on_bottom"):
                    values.append(ua.Variant(bool(getattr(sp, field)), ua.VariantType.Boolean))
                elif field == "block_speed":
                    bs = sp.block_speed
                    values.append(
                        ua.Variant(0.0 if bs is None else float(bs), ua.VariantType.Double)
                    )
                else:
                    values.append(ua.Variant(float(getattr(sp, field)), ua.VariantType.Double))
            await client.write_values(sp_nodes, values)
            await sim_obj.call_method(advance, ua.Variant(1, ua.VariantType.UInt32))
            m = await _read(client, nodes, order)
            n += 1
            if progress is not None:
                progress(m)
        text = await nodes["Simulation/Summary"].read_value()
        return json.loads(text) if text else {}
