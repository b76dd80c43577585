"""report.html in a real browser: Debian's headless Chromium decodes every embedded figure.

Chromium is installed by ``make test``; without it these tests fail (never skip).
"""

import pytest

from compare.run import run
from compare.scene import Scene

SCENE = """
name = "browser"
[material]
p = 1.5
delta0 = 0.01
[solvers.characteristics]
[outputs]
profile_times = [0.0, "0.5 Ts", "1 Ts"]
spacetime = true
shock_time = true
scores = ["l1", "linf"]
"""


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    """A real scene's report: profiles, space-time and scores figures."""
    out = tmp_path_factory.mktemp("browser") / "report"
    run(Scene.from_toml(SCENE)).write(out)
    return out / "report.html"


def test_html_every_image_decodes(page, browser):
    widths = browser.image_widths(page)
    assert len(widths) == page.read_text().count("data:image/png;base64,") == 3
    assert all(w > 0 for w in widths), widths


def test_html_screenshot(page, browser):
    data = browser.screenshot(page)
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(data) > 50_000  # text, tables and figures, not a blank page
