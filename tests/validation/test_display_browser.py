"""The rig display in a real browser: headless Chromium (Debian's ``chromium``) driven by
Playwright loads the page of a `drillsim serve` process, sees the depth grow, switches units,
changes a WOB limit on the ADR screen, and finds the change in the store and in the
autodriller's setpoint; the scenario's names, written with markup in them, are shown as
text. With ``DRILLSIM_SCREENSHOTS=DIR`` it leaves a screenshot of each screen there
(``docs/images`` holds the ones in the README), of the well with its own names."""

import json
import os
import shutil
import time
import urllib.request
from pathlib import Path

import pytest

sync_api = pytest.importorskip("playwright.sync_api", reason="Playwright is not installed")
pytest.importorskip("fastapi", reason="the display needs the 'display' extra")
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
if CHROMIUM is None:
    pytest.skip(
        "no chromium on this machine (apt-get install chromium): the browser test needs it",
        allow_module_level=True,
    )

from drillsim.store import RunStore  # noqa: E402

TOKEN = "browser-test-token"
# Chromium flags for a closed network and no screen: no sandbox as root, no GPU, and none of
# the background connections a closed network refuses
ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


#: Markup in the names of a shared scenario file. They went into the page as markup: a
#: formation called "<img onerror=...>" ran its script in every viewer's browser, the
#: driller's token (in the page's address) within its reach.
EVIL = '<img id="injected" src="x" onerror="document.title=\'run\'">'


@pytest.fixture
def server(tmp_path, serve_process):
    """The short well, its formations and target named with markup in front (their own
    names for the screenshots), served."""
    import yaml

    from drillsim.scenario import scenario_yaml

    data = yaml.safe_load(scenario_yaml("short"))
    mark = "" if os.environ.get("DRILLSIM_SCREENSHOTS") else EVIL
    for f in data["formations"]:
        f["name"] = f"{mark}{f['name']}"
    data["well"]["targets"][0]["name"] = f"{mark}T1"
    path = tmp_path / "short-named.yaml"
    path.write_text(yaml.safe_dump(data))
    m = serve_process(
        [path, "--port", 0, "--realtime", 150, "--store", tmp_path, "--token", TOKEN],
        r"viewers:\s+(http://\S+)",
    )
    return m.group(1), tmp_path


def _state(url):
    with urllib.request.urlopen(url + "api/state", timeout=10) as r:
        return json.loads(r.read())


def _number(page, channel):
    text = page.locator(f'.num[data-channel="{channel}"] .value').inner_text()
    return float(text.replace(",", "")) if text not in ("—", "") else None


def test_the_driller_changes_a_wob_limit_in_the_browser(server):
    url, store = server
    shots = os.environ.get("DRILLSIM_SCREENSHOTS")
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS, headless=True)
        page = browser.new_page(viewport={"width": 1400, "height": 950})
        page.goto(f"{url}?token={TOKEN}")
        page.wait_for_selector('.num[data-channel="hole_depth"]', timeout=30_000)
        page.select_option("#units", "metric")
        # the depth grows
        page.wait_for_function(
            '() => { const v = document.querySelector(\'.num[data-channel="hole_depth"] '
            ".value'); return v && parseFloat(v.textContent.replace(/,/g, '')) > 1200.5; }",
            timeout=60_000,
        )
        d0 = _number(page, "hole_depth")
        page.wait_for_function(
            f'() => parseFloat(document.querySelector(\'.num[data-channel="hole_depth"] '
            f".value').textContent.replace(/,/g, '')) > {d0} + 0.3",
            timeout=60_000,
        )
        # units: metres to feet
        page.select_option("#units", "field")
        unit = page.locator('.num[data-channel="hole_depth"] .unit').inner_text()
        assert unit == "ft"
        assert _number(page, "hole_depth") > 1200.0 / 0.3048 * 0.999
        if shots:
            Path(shots).mkdir(parents=True, exist_ok=True)
            page.wait_for_timeout(1500)
            page.screenshot(path=f"{shots}/display_drilling.png")
        page.select_option("#units", "metric")
        # the ADR screen: a WOB limit of 45 kN
        page.click('button.tab[data-screen="adr"]')
        page.wait_for_selector('#limiters tr[data-limiter="wob"]')
        page.fill("#lim_wob_max", "45")
        page.click("#limitsform button[type=submit]")
        page.wait_for_selector(".message.ok", timeout=30_000)
        assert "wob_max" in page.locator("#message").inner_text()
        if shots:
            page.wait_for_timeout(1500)
            page.screenshot(path=f"{shots}/display_adr.png")
            for screen in ("optimisation", "directional", "alarms"):
                page.click(f'button.tab[data-screen="{screen}"]')
                page.wait_for_timeout(2500 if screen == "optimisation" else 1200)
                page.screenshot(path=f"{shots}/display_{screen}.png")
        # a bad value is refused in the page and changes nothing
        page.click('button.tab[data-screen="adr"]')
        page.fill("#lim_wob_max", "-3")
        page.click("#limitsform button[type=submit]")
        page.wait_for_selector(".message.refused", timeout=30_000)
        assert "limits.wob_max" in page.locator("#message").inner_text()
        # the scenario's names are shown as text, not run as markup
        for screen, box, name in (
            ()
            if shots
            else (
                ("optimisation", "#optinfo", "Shale"),
                ("directional", "#dirinfo", "T1"),
            )
        ):
            page.click(f'button.tab[data-screen="{screen}"]')
            shown = json.dumps(EVIL + name)  # the name as text, whole
            page.wait_for_function(
                f"() => document.querySelector('{box}').textContent.includes({shown})",
                timeout=60_000,
            )
        assert page.evaluate("() => document.querySelector('#injected')") is None
        assert page.title() != "run"
        browser.close()
    # the autodriller's setpoint obeys it (it ramps down at the WOB rate) ...
    t0 = time.perf_counter()
    while True:
        st = _state(url)
        if st["adr"]["limits"]["wob_max"] == pytest.approx(45e3) and (
            st["values"]["wob_setpoint"] <= 45e3 + 1.0
        ):
            break
        assert time.perf_counter() - t0 < 120, st["adr"]
        time.sleep(0.5)
    # ... and the store has the change, with its time and MD
    rs = RunStore(store, create=False)
    try:
        run_id = rs.runs()[-1]["run_id"]
        ops = [m for _, k, m in rs.events(run_id) if k == "operator"]
    finally:
        rs.close()
    assert any(m.startswith("limit wob_max [N]: none -> 45000 at ") for m in ops), ops
    assert len(ops) == 1  # the refused one left nothing
