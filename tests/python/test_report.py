"""rendeq report in a real browser: headless Chromium loads the page with no errors, every image
decodes, the exposure slider changes the pixels as the tone mapping says (docs/report.md)."""
import json
import os
import re
import shutil
import subprocess

import numpy as np
import pytest

import rendeq
from conftest import run_cli, scene_path

CHROMIUM = shutil.which("chromium")


def srgb8(v):
    """rendeq's PNG mapping (src/io/output.cpp, to_srgb8): clamp, sRGB curve [IEC 61966-2-1], 8 bits."""
    v = np.clip(np.nan_to_num(v), 0, 1)
    return np.round(255 * np.where(v <= 0.0031308, 12.92 * v, 1.055 * v ** (1 / 2.4) - 0.055)).astype(int)


def browse(page, tmp_path, *flags, fragment="#selftest"):
    """Chromium headless on file://page + fragment; returns (stdout, stderr)."""
    p = subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                        f"--user-data-dir={tmp_path / 'profile'}", "--enable-logging=stderr", "--v=0", *flags,
                        f"file://{page}{fragment}"], capture_output=True, text=True, timeout=120,
                       env={**os.environ, "HOME": str(tmp_path)})
    return p.stdout, p.stderr


def make_outputs(d):
    scene = scene_path("cornell-box.json")
    run_cli("render", scene, "--resolution", "48x48", "--spp", "4", "-q", "-o", d / "path.exr")
    run_cli("render", scene, "--resolution", "48x48", "--spp", "1", "--integrator", "local", "-q",
            "-o", d / "local.exr")
    run_cli("compare", d / "local.exr", d / "path.exr", "-q", "--heatmap", d / "local-vs-path.png",
            "--json", d / "local-vs-path.json")
    run_cli("ladder", scene, "--ref", d / "path.exr", "--resolution", "48x48", "--spp", "1", "-o", d / "ladder")
    run_cli("converge", scene, "--ref", d / "path.exr", "--resolution", "48x48", "--max-spp", "2", "--max-time", "1",
            "--local-spp", "1", "--estimators", "mis", "-o", d / "converge")


def selftest(page, tmp_path):
    out, err = browse(page, tmp_path, "--dump-dom")
    m = re.search(r'<pre id="selftest">(.*?)</pre>', out, re.S)
    assert m, f"no self-test record in the page\n{err[-2000:]}"
    console_errors = [l for l in err.splitlines() if "CONSOLE" in l and ("Uncaught" in l or "rror" in l)]
    return json.loads(m.group(1).replace("&quot;", '"').replace("&amp;", "&")), console_errors


def check_record(rec, console_errors, exr):
    assert rec["errors"] == [] and console_errors == []
    assert rec["images"] >= 1 and rec["decoded"] == rec["images"]
    assert rec["canvases"] >= 3 and rec["drawn"] == rec["canvases"]
    p = rec["probe"]
    lin = rendeq.read_exr(exr)[p["y"], p["x"]]
    assert p["exposure_before"] == 0 and p["exposure_after"] == -1 and p["label"] == "-1.0 EV"
    assert np.abs(np.array(p["before"][:3]) - srgb8(lin)).max() <= 1, (p, srgb8(lin))
    assert np.abs(np.array(p["after"][:3]) - srgb8(lin * 0.5)).max() <= 1, (p, srgb8(lin * 0.5))
    assert p["before"] != p["after"]


@pytest.mark.skipif(CHROMIUM is None, reason="chromium is not installed (scripts/install-deps.sh installs it)")
def test_report_in_chromium(tmp_path):
    d = tmp_path / "out"
    d.mkdir()
    make_outputs(d)
    page = tmp_path / "report.html"
    run_cli("report", d, "-o", page)
    html = page.read_text()
    assert "http://" not in html and "https://" not in html  # self-contained
    dom, _ = browse(page, tmp_path, "--dump-dom", fragment="")  # the page as its script builds it
    for section in ("<h2>Comparisons</h2>", "<h2>Images</h2>", "<h2>Effect ladder: ", "<h2>Convergence: ",
                    "colour bar from 0 to ", "<td>7. full</td>"):
        assert section in dom
    rec, console_errors = selftest(page, tmp_path)
    # <img>: the heat map, 7 rung error maps, the ladder strip, the convergence plot; canvases: 9 EXRs + the swipe
    assert rec["images"] == 10 and rec["canvases"] == 10
    probed = sorted(d.rglob(rec["probe"]["image"]))  # the first image of the page (a file name)
    assert len(probed) == 1
    check_record(rec, console_errors, probed[0])
    shot = tmp_path / "report.png"
    browse(page, tmp_path, "--window-size=1200,1400", f"--screenshot={shot}", fragment="")
    assert shot.stat().st_size > 10000
    artifacts = os.environ.get("RENDEQ_ARTIFACT_DIR")
    if artifacts:
        os.makedirs(artifacts, exist_ok=True)
        shutil.copy(shot, os.path.join(artifacts, "report.png"))

    # The broken case: a page whose slider does nothing is caught.
    broken = tmp_path / "broken.html"
    broken.write_text(html.replace('addEventListener("input", e => setExposure(e.target.value))',
                                   'addEventListener("input", e => 0)'))
    rec, console_errors = selftest(broken, tmp_path)
    with pytest.raises(AssertionError):
        check_record(rec, console_errors, probed[0])


def test_report_bad_input(tmp_path):
    p = run_cli("report", tmp_path / "nothing-here", "-o", tmp_path / "r.html", check=False)
    assert p.returncode == 2 and "nothing-here: not a directory" in p.stderr
    (tmp_path / "empty").mkdir()
    p = run_cli("report", tmp_path / "empty", "-o", tmp_path / "r.html", check=False)
    assert p.returncode == 2 and "no outputs of rendeq" in p.stderr
    assert not (tmp_path / "r.html").exists()
