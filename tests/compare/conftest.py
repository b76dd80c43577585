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


#: A small pulse scene with everything a report can show: two continuum methods (the
#: characteristics stop at T_s, so the two have different times), the space-time
#: record, the numerical shock time and scores. A few seconds to run.
PULSE = """
name = "pulse"
[material]
p = 1.5
delta0 = 0.01
[initial]
profile = "sech"
a = 0.01
b = 0.3
[solvers.characteristics]
[solvers.godunov]
cells_per_site = 2
[outputs]
profile_times = [0.0, "0.5 Ts", "1.5 Ts"]
spacetime = true
shock_time = true
scores = ["linf", "l1", "shape"]
"""


@pytest.fixture(scope="session")
def pulse_toml() -> str:
    """The TOML text of :data:`PULSE`."""
    return PULSE
