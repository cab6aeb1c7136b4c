"""rendeq.render against `rendeq render`: the same pixels bit for bit, deterministic, every integrator."""
import numpy as np
import pytest

import rendeq
from conftest import run_cli, scene_path


def bits(a):
    return np.ascontiguousarray(a, dtype=np.float32).view(np.uint32)


@pytest.mark.parametrize("args,kw", [
    (["--spp", "4", "--seed", "3"], dict(spp=4, seed=3)),
    (["--spp", "3", "--sampler", "independent", "--seed", "7"], dict(spp=3, sampler="independent", seed=7)),
    (["--spp", "2", "--integrator", "local", "--shading", "gouraud", "--lighting", "blinn-phong"],
     dict(spp=2, integrator="local", shading="gouraud", lighting="blinn-phong")),
    (["--spp", "2", "--integrator", "direct", "--estimator", "nee"], dict(spp=2, integrator="direct", estimator="nee")),
])
def test_image_identical_to_cli_exr(tmp_path, args, kw):
    exr = tmp_path / "cli.exr"
    scene = scene_path("cornell-box-spheres.json")
    run_cli("render", scene, "--resolution", "40x30", "-q", "--variance", "-o", exr, *args)
    result = rendeq.render(rendeq.load(scene, resolution=(40, 30)), **kw)
    assert result.image.dtype == np.float32 and result.image.shape == (30, 40, 3)
    cli_image, attrs = rendeq.read_exr(exr, attributes=True)
    assert np.array_equal(bits(result.image), bits(cli_image))
    assert np.array_equal(bits(result.variance), bits(rendeq.read_exr(exr, layer="variance.")))
    assert result.stats["spp"] == int(attrs["rendeq:spp"]) == kw["spp"]
    assert result.image.any()


def test_written_exr_matches_cli(tmp_path):
    """rendeq.write_exr writes the same pixels and header keys; `rendeq compare` sees no difference."""
    scene = scene_path("cornell-box.json")
    run_cli("render", scene, "--resolution", "24x24", "--spp", "2", "-q", "-o", tmp_path / "cli.exr")
    rendeq.write_exr(tmp_path / "py.exr", rendeq.render(rendeq.load(scene, resolution=(24, 24)), spp=2))
    out = run_cli("compare", tmp_path / "py.exr", tmp_path / "cli.exr", "--json", tmp_path / "m.json")
    m = rendeq.compare(tmp_path / "py.exr", tmp_path / "cli.exr")
    assert m["overall"]["mse"] == 0 and m["overall"]["max_abs"] == 0, out.stdout
    _, cli_attrs = rendeq.read_exr(tmp_path / "cli.exr", attributes=True)
    _, py_attrs = rendeq.read_exr(tmp_path / "py.exr", attributes=True)
    assert set(cli_attrs) <= set(py_attrs)
    for k in ("rendeq:spp", "rendeq:seed", "rendeq:sampler", "rendeq:integrator", "rendeq:max_depth"):
        assert py_attrs[k] == cli_attrs[k]


def test_deterministic_across_runs_and_threads(box_dict):
    scene = rendeq.load_dict(box_dict)
    a = rendeq.render(scene, spp=8, seed=5, threads=1)
    b = rendeq.render(scene, spp=8, seed=5, threads=2)
    c = rendeq.render(scene, spp=8, seed=5)
    assert np.array_equal(bits(a.image), bits(b.image)) and np.array_equal(bits(a.image), bits(c.image))
    d = rendeq.render(scene, spp=8, seed=6)
    assert not np.array_equal(a.image, d.image)  # the seed is used


def test_stats_and_zero_copy(box_dict):
    r = rendeq.render(rendeq.load_dict(box_dict), spp=4)
    assert r.stats["spp"] == 4 and r.stats["integrator"] == "path" and r.stats["resolution"] == [16, 12]
    assert r.scene == "<dict>" and r.stats["warnings"] == []
    assert not r.image.flags.owndata and r.image.base is not None  # a view of the render's buffer
    assert r.image.flags.c_contiguous and r.image.flags.writeable


def test_editing_the_scene_changes_the_render(box_dict):
    scene = rendeq.load_dict(box_dict)
    a = rendeq.render(scene, spp=4)
    scene.lights[0]["intensity"] = [10, 10, 10]
    b = rendeq.render(scene, spp=4)
    assert np.allclose(b.image, 2 * a.image, rtol=1e-5, atol=0)
    scene.camera["resolution"] = [8, 6]
    assert rendeq.render(scene, spp=1).image.shape == (6, 8, 3)
    assert box_dict["lights"][0]["intensity"] == [5, 5, 5]  # load_dict copied the dict


def test_local_model_stats(box_dict):
    r = rendeq.render(rendeq.load_dict(box_dict), integrator="local", shading="flat", spp=1)
    assert r.stats["local"]["shading"] == "flat" and r.stats["integrator"] == "local"


def test_bit_comparison_catches_broken_images(tmp_path):
    """The broken cases the comparison above must see: one sample fewer, and one pixel off by one ULP."""
    scene = scene_path("cornell-box.json")
    run_cli("render", scene, "--resolution", "16x16", "--spp", "4", "-q", "-o", tmp_path / "cli.exr")
    cli_image = rendeq.read_exr(tmp_path / "cli.exr")
    fewer = rendeq.render(rendeq.load(scene, resolution=(16, 16)), spp=3)
    assert not np.array_equal(bits(fewer.image), bits(cli_image))
    same = rendeq.render(rendeq.load(scene, resolution=(16, 16)), spp=4)
    assert np.array_equal(bits(same.image), bits(cli_image))
    same.image[8, 8, 1] = np.nextafter(same.image[8, 8, 1], np.float32(np.inf))
    assert not np.array_equal(bits(same.image), bits(cli_image))


def test_texture_filter_matches_cli(tmp_path):
    # The local model reads textures with the trilinear filter when asked (docs/textures.md,
    # "Mip-mapping"); rendeq.render's texture_filter gives the CLI's pixels, and differs from bilinear.
    scene = scene_path("cornell-box-textured.json")
    images = {}
    for f in ("bilinear", "trilinear"):
        exr = tmp_path / f"{f}.exr"
        run_cli("render", scene, "--resolution", "48x48", "-q", "-o", exr, "--spp", "2", "--integrator", "local",
                "--texture-filter", f)
        result = rendeq.render(rendeq.load(scene, resolution=(48, 48)), spp=2, integrator="local", texture_filter=f)
        assert np.array_equal(bits(result.image), bits(rendeq.read_exr(exr)))
        assert result.stats["texture_filter"] == f
        images[f] = result.image
    assert not np.array_equal(images["bilinear"], images["trilinear"])
    with pytest.raises(ValueError, match="texture_filter"):
        rendeq.render(rendeq.load(scene, resolution=(8, 8)), spp=1, texture_filter="nearest")
