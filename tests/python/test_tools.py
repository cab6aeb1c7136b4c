"""rendeq.compare and rendeq.brdf_test give the CLI's results; read_exr/write_exr round-trip."""
import json

import numpy as np
import pytest

import rendeq
from conftest import run_cli, scene_path


def test_compare_equals_cli_json(tmp_path):
    scene = scene_path("cornell-box.json")
    for name, extra in (("a", ["--spp", "2"]), ("b", ["--spp", "8", "--seed", "1"])):
        run_cli("render", scene, "--resolution", "20x20", "-q", "-o", tmp_path / f"{name}.exr", *extra)
    run_cli("compare", tmp_path / "a.exr", tmp_path / "b.exr", "-q", "--json", tmp_path / "m.json")
    cli = json.loads((tmp_path / "m.json").read_text())
    py = rendeq.compare(tmp_path / "a.exr", tmp_path / "b.exr", heatmap=tmp_path / "h.png")
    assert (tmp_path / "h.png").stat().st_size > 0 and py.pop("heatmap")["max"] > 0
    assert py == cli  # every metric, the same doubles
    arrays = rendeq.compare(rendeq.read_exr(tmp_path / "a.exr"), rendeq.read_exr(tmp_path / "b.exr"))
    assert arrays["overall"] == cli["overall"] and arrays["overall"]["rmse"] > 0


def test_exr_round_trip(tmp_path):
    rng = np.random.default_rng(1)
    img = rng.random((5, 7, 3), dtype=np.float32)
    rendeq.write_exr(tmp_path / "x.exr", img, attributes={"note": "hi"})
    back, attrs = rendeq.read_exr(tmp_path / "x.exr", attributes=True)
    assert np.array_equal(back, img) and attrs["note"] == "hi"
    rendeq.write_exr(tmp_path / "y.exr", img.astype(np.float64))  # converted to float32
    assert np.array_equal(rendeq.read_exr(tmp_path / "y.exr"), img)


def test_brdf_test_equals_cli_json(tmp_path):
    run_cli("brdf-test", "--brdf", "phong", "--param", "shininess=10", "--theta", "60", "-q",
            "--histograms", "none", "--json", tmp_path / "b.json")
    cli = json.loads((tmp_path / "b.json").read_text())
    py = rendeq.brdf_test("phong", shininess=10, theta=60)
    assert py["pass"] is True and len(py["cases"]) == 1
    for case in (cli, py):
        for c in case["cases"]:
            c.pop("seconds")
    assert py == cli


def test_brdf_test_bad_input():
    with pytest.raises(ValueError, match=r"did you mean 'phong'"):
        rendeq.brdf_test("phongg")
    with pytest.raises(ValueError, match=r"unknown parameter 'shinyness' \(did you mean 'shininess'"):
        rendeq.brdf_test("phong", shinyness=3)
    with pytest.raises(ValueError, match=r"samples must be in \[1920"):
        rendeq.brdf_test("phong", samples=1000)
    assert "ggx" in rendeq.brdf_names()
