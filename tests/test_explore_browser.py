"""`flapfoil explore` in a real browser: Debian's Chromium driven by Playwright.

The explorer runs as its own process on a free loopback port; the page is loaded from a
link with dotted case keys, and every `thrust gain: X.XXX` it shows must equal
`flapfoil run --json` for the case in the URL. The screenshot goes to docs/figures/
explorer.png when FLAPFOIL_UPDATE_FIGURES=1 (else into the test's temporary folder).
Without Playwright or Chromium the test is skipped, except in CI (CI set), where it fails."""

from __future__ import annotations

import os
import re
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path
from urllib.parse import parse_qsl, urlparse

import pytest

from cli_helpers import json_of, run_cli

CHROMIUM = "/usr/bin/chromium"
FLAGS = ["--no-sandbox", "--headless", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]
GAIN = re.compile(r"thrust gain: (\d+\.\d{3})")
FIGURE = Path(__file__).parents[1] / "docs" / "figures" / "explorer.png"

if not os.environ.get("CI"):
    pytest.importorskip("playwright")
    pytest.importorskip("panel")
    if not Path(CHROMIUM).exists():
        pytest.skip("Debian's chromium is not installed", allow_module_level=True)
from playwright.sync_api import expect, sync_playwright  # noqa: E402


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def sweep_result(tmp_path_factory):
    import flapfoil as ff

    folder = tmp_path_factory.mktemp("sweep")
    ds = ff.sweep(axes={"motion.strouhal": [0.2, 0.3, 0.4], "motion.phase_deg": [80.0, 90.0]}, out=folder)
    return folder, ds


@pytest.fixture(scope="module")
def explorer(sweep_result):
    """Base URL of `flapfoil explore --no-browser` on a free port (the sweep in its map tab)."""
    port = free_port()
    proc = subprocess.Popen([sys.executable, "-m", "flapfoil", "explore", "--no-browser", "--port", str(port),
                             "--sweep", str(sweep_result[0])], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                break
        if proc.poll() is not None:
            pytest.fail(f"flapfoil explore exited: {proc.stdout.read()}")
        time.sleep(0.2)
    yield f"http://127.0.0.1:{port}"
    proc.terminate()
    output = proc.communicate(timeout=20)[0]
    # a page still connected while the server stops: tornado logs the write to its closed socket
    # (seen once in a full suite run); any other traceback is the explorer's
    closed = r"Task exception was never retrieved\n.*?\ntornado\.websocket\.WebSocketClosedError\n"
    assert "Traceback" not in re.sub(closed, "", output, flags=re.S), output


@pytest.fixture(scope="module")
def page(explorer, tmp_path_factory):
    with sync_playwright() as p:
        context = p.chromium.launch_persistent_context(str(tmp_path_factory.mktemp("chromium")),
                                                       executable_path=CHROMIUM, args=FLAGS,
                                                       viewport={"width": 1400, "height": 1000})
        yield context.new_page()
        context.close()


def cli_gain(url: str, tmp_path: Path, capsys, monkeypatch) -> str:
    """`flapfoil run CASE --json` for the dotted keys of a URL, gain to three decimals."""
    tables: dict[str, dict] = {}
    for key, value in parse_qsl(urlparse(url).query):
        table, name = key.split(".")
        tables.setdefault(table, {})[name] = value
    lines = []
    for table, values in tables.items():
        lines.append(f"[{table}]")
        lines += [f"{k} = {v}" if re.fullmatch(r"[-+0-9.eE]+", v) else f'{k} = "{v}"' for k, v in values.items()]
    path = tmp_path / "case.toml"
    path.write_text("\n".join(lines) + "\n")
    code, out, err = run_cli(["run", path, "--json"], capsys, monkeypatch)
    assert code == 0, err
    return f"{json_of(out)['thrust_gain']:.3f}"


def shown_gain(page, not_equal: str | None = None) -> str:
    loc = page.get_by_text(GAIN)
    if not_equal is not None:
        expect(loc).not_to_have_text(f"thrust gain: {not_equal}", timeout=60_000)
    loc.wait_for(timeout=60_000)
    return GAIN.search(loc.inner_text()).group(1)


def set_input(page, label: str, value: str):
    box = page.get_by_label(label, exact=True)
    box.fill(value)
    box.press("Enter")


def test_link_input_url_and_gain_agree_with_the_cli(page, explorer, tmp_path, capsys, monkeypatch):
    page.goto(f"{explorer}/?motion.strouhal=0.4&simulation.model=quasi-steady")
    first = shown_gain(page)
    assert first == cli_gain(page.url, tmp_path, capsys, monkeypatch)
    assert page.get_by_label("St = 2 f h0 / U", exact=True).input_value() == "0.4"   # the link set the input

    set_input(page, "Psi (heave lags pitch), deg", "70")
    page.wait_for_function("() => location.search.includes('motion.phase_deg=70')", timeout=30_000)
    second = shown_gain(page, not_equal=first)
    query = dict(parse_qsl(urlparse(page.url).query))
    assert query["motion.strouhal"] == "0.4" and query["motion.phase_deg"] == "70"
    assert second != first and second == cli_gain(page.url, tmp_path, capsys, monkeypatch)

    set_input(page, "or f, Hz", "0.3")   # the other member of the pair: St becomes derived
    page.wait_for_function("() => location.search.includes('motion.frequency_hz=0.3')", timeout=30_000)
    third = shown_gain(page, not_equal=second)
    assert "motion.strouhal" not in page.url
    assert third == cli_gain(page.url, tmp_path, capsys, monkeypatch)
    expect(page.get_by_text("cycle metrics")).to_be_visible()
    page.screenshot(path=str(FIGURE if os.environ.get("FLAPFOIL_UPDATE_FIGURES") else tmp_path / "explorer.png"))


def test_bad_input_shows_the_cli_one_line_message(page, explorer, tmp_path, capsys, monkeypatch):
    page.goto(f"{explorer}/?motion.alpha_max_deg=85")
    error = page.get_by_text(re.compile(r"^error: "))
    error.wait_for(timeout=60_000)
    (tmp_path / "bad.toml").write_text("[motion]\nalpha_max_deg = 85\n")
    code, _, err = run_cli(["run", tmp_path / "bad.toml", "--json"], capsys, monkeypatch)
    assert code == 2
    assert error.inner_text().strip() == err.strip()          # the same single line
    expect(page.get_by_text("thrust gain: -")).to_be_visible()
    set_input(page, "or alpha_max, deg", "30")               # fixed: the message goes, a gain comes
    assert shown_gain(page) == cli_gain(page.url, tmp_path, capsys, monkeypatch)
    expect(error).to_be_hidden()


def test_sweep_map_tab_shows_the_sweep_values(page, explorer, sweep_result):
    _, ds = sweep_result
    page.goto(explorer)
    shown_gain(page)
    page.get_by_text("sweep map", exact=True).click()
    canvas = page.locator("canvas").locator("visible=true").first
    expect(canvas).to_be_visible()
    box = canvas.bounding_box()
    tip = page.get_by_text(re.compile(r"^map "))
    # x = strouhal (3 cells), y = phase_deg (2 cells): hover cells across the plot frame
    for fx, fy in ((0.23, 0.3), (0.23, 0.67), (0.48, 0.3), (0.74, 0.67)):
        page.mouse.move(box["x"] + fx * box["width"], box["y"] + fy * box["height"])
        tip.first.wait_for(timeout=10_000)
        x, y, value = re.fullmatch(r"map (\S+), (\S+): (\S+)", tip.first.inner_text().strip()).groups()
        expected = ds["thrust_gain"].sel(strouhal=float(x), phase_deg=float(y)).item()
        assert abs(float(value) - expected) <= 5e-5
