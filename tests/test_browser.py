"""The report page in a real browser: headless Chromium renders index.html, takes a screenshot, and the test fails
on a broken image or an empty page. Skipped (with the reason) when Chromium is not installed.

Broken images are found by the browser itself: a copy of the page gets a small script that, after load, writes
``complete``/``naturalWidth`` of every ``<img>`` into the DOM, which ``--dump-dom`` returns. The report itself
carries no script.
"""
from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from ifd.report.build import write_report
from ifd.report.case import parse_case

pytestmark = pytest.mark.browser

CHROMIUM = next((p for p in (os.environ.get("IFD_CHROMIUM"), shutil.which("chromium"), shutil.which("chromium-browser"),
                             shutil.which("google-chrome")) if p), None)
if CHROMIUM is None:
    pytest.skip("headless Chromium not found (install the Debian packages chromium and chromium-driver, or set "
                "IFD_CHROMIUM); the browser test is skipped", allow_module_level=True)

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync", "--hide-scrollbars",
         "--allow-file-access-from-files"]

PROBE = """<script>
window.addEventListener('load', function () {
  var imgs = Array.prototype.slice.call(document.images), bad = [];
  imgs.forEach(function (im) { if (!im.complete || im.naturalWidth === 0) bad.push(im.getAttribute('src')); });
  var d = document.createElement('pre'); d.id = 'ifd-probe';
  d.textContent = 'IMAGES=' + imgs.length + ' BROKEN=' + JSON.stringify(bad) +
                  ' TEXT=' + document.body.innerText.trim().length + ' HEIGHT=' + document.body.scrollHeight;
  document.body.appendChild(d);
});
</script></body>"""


def _chromium(args, tmp_path, timeout=90):
    ud = tmp_path / "chromium-profile"
    ud.mkdir(exist_ok=True)
    return subprocess.run([CHROMIUM, *FLAGS, f"--user-data-dir={ud}", *args], capture_output=True, text=True,
                          timeout=timeout)


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("browser") / "latest"
    write_report(parse_case("[checks]\njsbsim = false\npaper = false\n"), out)
    return out


def _probe(page: Path, tmp_path: Path) -> dict:
    probe = page.parent / "_probe.html"
    probe.write_text(page.read_text().replace("</body>", PROBE, 1))
    r = _chromium(["--virtual-time-budget=10000", "--dump-dom", probe.as_uri()], tmp_path)
    probe.unlink()
    m = re.search(r"IMAGES=(\d+) BROKEN=(\[.*?\]) TEXT=(\d+) HEIGHT=(\d+)", r.stdout)
    assert m, f"the probe did not run in Chromium: {r.stderr[-500:]}"
    return {"images": int(m.group(1)), "broken": json.loads(m.group(2)), "text": int(m.group(3)),
            "height": int(m.group(4))}


def test_report_renders_without_broken_images(report, tmp_path):
    res = _probe(report / "index.html", tmp_path)
    figures = list((report / "figures").glob("*.png"))
    assert res["images"] == len(figures) > 0
    assert res["broken"] == []
    assert res["text"] > 2000 and res["height"] > 2000


def test_broken_image_is_detected(report, tmp_path):
    # the same probe on a copy whose figure file is gone must report it (the check can fail)
    bad = tmp_path / "bad"
    shutil.copytree(report, bad)
    victim = sorted((bad / "figures").glob("*.png"))[0]
    victim.unlink()
    res = _probe(bad / "index.html", tmp_path)
    assert res["broken"] == [f"figures/{victim.name}"]


def test_screenshot_is_not_empty(report, tmp_path):
    shot = Path(os.environ.get("IFD_SCREENSHOT_DIR", tmp_path)) / "report.png"
    r = _chromium(["--window-size=1200,2400", f"--screenshot={shot}", (report / "index.html").as_uri()], tmp_path)
    assert shot.is_file(), r.stderr[-500:]
    import matplotlib.image as mpimg

    img = mpimg.imread(shot)
    assert img.shape[0] >= 2000 and img.shape[1] >= 1100
    gray = img[..., :3].mean(axis=-1)
    # an empty (white) page has no variation; the report has text, tables and figures in every band
    assert gray.std() > 0.05
    bands = np.array_split(gray, 6, axis=0)
    assert all(b.std() > 0.02 for b in bands[:4])
