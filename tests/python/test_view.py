"""The walk in a browser: `biped-cosim view` writes one self-contained walk.html, and headless Chromium (Debian
`chromium`, installed by scripts/setup.sh) renders it with WebGL (SwiftShader, no GPU needed).

Asserted:
- the page needs no network: no http(s) URL is loaded (no src/href to one), and the viewer reports no error
  (its #error element stays empty in the DOM after the scripts ran, for the walk and for the system view);
- `#t=SECONDS` opens it paused at that moment (the time label reads it back);
- two moments render as non-blank pictures (pixel variance) that differ from each other, and differ where the
  robot is (the middle of the picture), not only in the time label.
"""
import os
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
# WebGL without a GPU: ANGLE on SwiftShader
FLAGS = ["--headless", "--no-sandbox", "--hide-scrollbars", "--mute-audio", "--no-first-run",
         "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--virtual-time-budget=4000"]
W, H = 960, 640

pytestmark = pytest.mark.skipif(CHROMIUM is None, reason="chromium not installed: run ./scripts/setup.sh")


def read_png(path):
    return np.asarray(Image.open(path).convert("RGB"), dtype=float)


def chromium(*args, timeout=120):
    r = subprocess.run([CHROMIUM, *FLAGS, *args], capture_output=True, text=True, timeout=timeout)
    return r


def screenshot(page, t, png):
    r = chromium(f"--screenshot={png}", f"--window-size={W},{H}", f"file://{page}#t={t}")
    assert png.exists(), f"no screenshot at t = {t}: {r.stderr[-2000:]}"
    return read_png(png)


def dom(page, t):
    r = chromium(f"--window-size={W},{H}", "--dump-dom", f"file://{page}#t={t}")
    assert r.returncode == 0, r.stderr[-2000:]
    return r.stdout


def view(cli, tmp_path, *args):
    out = tmp_path / "view"
    r = subprocess.run([str(cli), "view", *args, "--out", str(out)], capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr
    page = out / "walk.html"
    assert page.is_file()
    return page


def legs(img, t):
    """Both legs are in the 3-D part of the picture (below the title, above the controls): the left leg's blue
    and the right leg's orange cover at least 0.15 % of it each (measured 0.3-0.7 %; the thin ZMP lines alone stay
    below 0.1 %)."""
    r, b = img[100:-60, :, 0], img[100:-60, :, 2]
    left, right = ((b - r) > 60).mean(), ((r - b) > 60).mean()
    assert left > 0.0015 and right > 0.0015, f"t = {t}: no biped in the picture (left {left:.4f}, right {right:.4f})"


def check_page(page, t):
    text = page.read_text()
    assert not re.search(r"""(src|href)\s*=\s*["']?https?:""", text), "the page loads something from the network"
    d = dom(page, t)
    err = re.search(r'<div id="error">(.*?)</div>', d, re.S)
    assert err is not None and err.group(1).strip() == "", f"viewer error: {err.group(1) if err else d[-2000:]}"
    m = re.search(r'<span id="time">t = ([0-9.]+) s</span>', d)
    assert m is not None and abs(float(m.group(1)) - t) < 1e-3, m and m.group(0)
    assert re.search(r'<button id="play">Play</button>', d), "opened at #t, the walk is paused"


def test_two_moments_of_experiment_1_render_differently(cli, tmp_path):
    page = view(cli, tmp_path, "--experiment", "1", "--cycles", "1")
    size = page.stat().st_size
    assert size < 2_000_000, f"walk.html is {size} bytes"
    check_page(page, 0.3)
    a = screenshot(page, 0.3, tmp_path / "t0.3.png")
    b = screenshot(page, 0.9, tmp_path / "t0.9.png")
    assert a.shape == (H, W, 3) and b.shape == a.shape
    for img, t in ((a, 0.3), (b, 0.9)):
        assert img.std() > 12.0, f"t = {t}: blank picture (pixel std {img.std():.1f})"
        legs(img, t)
    diff = np.abs(a - b).max(axis=2)
    centre = diff[H // 6: H - H // 5, W // 5: W - W // 5]  # below the title, above the controls
    assert (diff > 30).mean() > 0.003, f"the two moments look the same ({(diff > 30).mean():.4f} of the pixels)"
    assert (centre > 30).mean() > 0.003, "the two moments differ only outside the robot's region"


@pytest.mark.skipif(not os.environ.get("BIPED_COSIM_PYTHON") and not os.path.exists(
    os.path.join(os.path.dirname(__file__), "..", "..", ".venv", "bin", "python")),
    reason="no Python with the co-simulation masters (scripts/setup.sh)")
def test_system_view_shows_the_arms_and_payload(cli, tmp_path):
    system = tmp_path / "system"
    env = dict(os.environ)
    env.setdefault("BIPED_COSIM_PYTHON", sys.executable)
    r = subprocess.run([str(cli), "cosim", "system", "--out", str(system), "--experiment", "1",
                        "--n-steps", "2", "--payload", "6"],
                       capture_output=True, text=True, env=env, timeout=1200)
    assert r.returncode == 0, r.stderr
    page = view(cli, tmp_path, "--system", str(system))
    text = page.read_text()
    assert text.count("kubir2_arm") >= 2 and '"kg":6.0' in text, "both arms and the payload are in the page"
    check_page(page, 1.0)
    a = screenshot(page, 1.0, tmp_path / "s1.png")
    b = screenshot(page, 1.6, tmp_path / "s2.png")
    for img, t in ((a, 1.0), (b, 1.6)):
        assert img.std() > 12.0, f"t = {t}: blank picture"
        legs(img, t)
    assert (np.abs(a - b).max(axis=2) > 30).mean() > 0.003
