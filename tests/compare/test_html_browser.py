"""report.html in a real browser: Debian's headless Chromium decodes every embedded figure.

Chromium is installed by ``make setup``; without it these tests fail (never skip).
"""

import importlib.util
import json
import re
import subprocess
from pathlib import Path

import pytest

from compare import report

CHROMIUM = Path("/usr/bin/chromium")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]
#: Writes the natural width of every <img> (-1 while not decoded) into the DOM on load.
CHECK = ('<script>window.addEventListener("load", function () {'
         'var w = []; for (var i = 0; i < document.images.length; i++) {'
         'var m = document.images[i]; w.push(m.complete ? m.naturalWidth : -1); }'
         'var p = document.createElement("pre"); p.id = "img-check";'
         'p.textContent = JSON.stringify(w); document.body.appendChild(p); });</script>')


def _make_result():
    """The report tests' stand-in result (loaded from the sibling test module)."""
    path = Path(__file__).with_name("test_report.py")
    spec = importlib.util.spec_from_file_location("_report_cases", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.make_result()


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    out = tmp_path_factory.mktemp("browser") / "report"
    report.write_report(_make_result(), out)
    return out / "report.html"


def _chromium(tmp_path, *args, timeout=120):
    assert CHROMIUM.exists(), "Chromium is missing: run `make setup` (installs it with apt)"
    cmd = [str(CHROMIUM), *FLAGS, f"--user-data-dir={tmp_path / 'profile'}", *args]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    return done.stdout


def test_html_every_image_decodes(page, tmp_path):
    probe = tmp_path / "probe.html"
    probe.write_text(page.read_text().replace("</body>", CHECK + "</body>"))
    dom = _chromium(tmp_path, "--virtual-time-budget=5000", "--dump-dom", probe.as_uri())
    found = re.search(r'<pre id="img-check">([^<]*)</pre>', dom)
    assert found, "the probe script did not run"
    widths = json.loads(found.group(1))
    assert len(widths) == page.read_text().count("data:image/png;base64,") == 3
    assert all(w > 0 for w in widths), widths


def test_html_screenshot(page, tmp_path):
    shot = tmp_path / "shot.png"
    _chromium(tmp_path, f"--screenshot={shot}", "--window-size=1200,2000", page.as_uri())
    data = shot.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(data) > 50_000  # text, tables and figures, not a blank page
