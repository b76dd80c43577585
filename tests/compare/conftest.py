"""Shared by the compare tests: Debian's headless Chromium, for reports in a browser.

Chromium is installed by ``make test`` (the Makefile's ``browser`` rule); without it the
browser tests fail, they never skip.
"""

import json
import re
import subprocess
from pathlib import Path

import pytest

CHROMIUM = Path("/usr/bin/chromium")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]
#: Writes the natural width of every <img> (-1 while not decoded) into the DOM on load.
PROBE = ('<script>window.addEventListener("load", function () {'
         'var w = []; for (var i = 0; i < document.images.length; i++) {'
         'var m = document.images[i]; w.push(m.complete ? m.naturalWidth : -1); }'
         'var p = document.createElement("pre"); p.id = "img-check";'
         'p.textContent = JSON.stringify(w); document.body.appendChild(p); });</script>')


class Browser:
    """Headless Chromium with a fresh profile in ``tmp``."""

    def __init__(self, tmp: Path):
        self.tmp = tmp

    def run(self, *args, timeout=120) -> str:
        assert CHROMIUM.exists(), "Chromium is missing: run `make test` (installs it with apt)"
        cmd = [str(CHROMIUM), *FLAGS, f"--user-data-dir={self.tmp / 'profile'}", *args]
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout,
                              check=False)
        assert done.returncode == 0, done.stderr[-2000:]
        return done.stdout

    def image_widths(self, page: Path) -> list[int]:
        """naturalWidth of every <img> of ``page`` once loaded (0: not decoded)."""
        probe = self.tmp / "probe.html"
        probe.write_text(page.read_text().replace("</body>", PROBE + "</body>"))
        dom = self.run("--virtual-time-budget=5000", "--dump-dom", probe.as_uri())
        found = re.search(r'<pre id="img-check">([^<]*)</pre>', dom)
        assert found, "the probe script did not run"
        return json.loads(found.group(1))

    def screenshot(self, page: Path, name="shot.png") -> bytes:
        shot = self.tmp / name
        self.run(f"--screenshot={shot}", "--window-size=1200,2000", page.as_uri())
        return shot.read_bytes()


@pytest.fixture
def browser(tmp_path) -> Browser:
    return Browser(tmp_path)
