"""Bad input raises with the loader's (and the CLI's) message; bad options name the option."""
import json

import numpy as np
import pytest

import rendeq
from conftest import run_cli


def test_bad_material_raises_loader_message(box_dict):
    box_dict["materials"]["white"]["albedo"] = 1.5
    with pytest.raises(rendeq.SceneError) as e:
        rendeq.load_dict(box_dict, name="box.json")
    msg = str(e.value)
    assert msg.startswith("box.json: /materials/white") and "albedo" in msg
    assert isinstance(e.value, ValueError)


def test_file_errors_are_the_cli_messages(tmp_path, box_dict):
    bad = tmp_path / "bad.json"
    bad.write_text('{"camera": {"resolution": [4, 4]},\n  "materials": {"m": {"type": "lambret"}} ')  # truncated
    with pytest.raises(rendeq.SceneError) as e:
        rendeq.load(bad)
    cli = run_cli("render", bad, "-o", tmp_path / "x.exr", check=False)
    assert cli.returncode == 2 and str(e.value) in cli.stderr, (str(e.value), cli.stderr)
    assert str(bad) in str(e.value) and "2:" in str(e.value)  # file and line
    box_dict["materials"]["white"]["type"] = "lambret"
    bad.write_text(json.dumps(box_dict))
    with pytest.raises(rendeq.SceneError) as e:
        rendeq.load(bad)
    cli = run_cli("render", bad, "-o", tmp_path / "x.exr", check=False)
    assert "lambert" in str(e.value) and str(e.value) in cli.stderr
    assert not (tmp_path / "x.exr").exists()


def test_edited_scene_checked_at_render(box_dict):
    scene = rendeq.load_dict(box_dict)
    scene.materials["white"]["albedo"] = -1
    with pytest.raises(rendeq.SceneError, match=r"<dict>: /materials/white"):
        rendeq.render(scene, spp=1)
    scene.materials["white"]["albedo"] = np.float64(0.5)  # numpy numbers are JSON numbers
    assert rendeq.render(scene, spp=1).spp == 1


def test_missing_file():
    with pytest.raises(rendeq.SceneError, match="no-such-scene.json"):
        rendeq.load("no-such-scene.json")


@pytest.mark.parametrize("kw,match", [
    (dict(integrator="pathh"), r"integrator: unknown value 'pathh' \(one of path, direct, local"),
    (dict(sampler="halton"), r"sampler: unknown value"),
    (dict(spp=0), r"spp must be in \[1, 2\^24\]"),
    (dict(time=float("nan")), r"time must be a finite number of seconds >= 0 \(0: no time budget\), got nan"),
    (dict(target_error=1e-12), r"target_error must be a finite number in \[1e-9, 10\] \(0: none\), got 1e-12"),
    (dict(shading="flat"), r"only apply to integrator='local'"),
    (dict(integrator="local", tessellation=1), r"tessellation"),
    (dict(effects="no-shadow"), r"effects: "),
])
def test_bad_options(box_dict, kw, match):
    with pytest.raises(ValueError, match=match):
        rendeq.render(rendeq.load_dict(box_dict), **kw)


def test_exr_outputs_checked(tmp_path, box_dict):
    r = rendeq.render(rendeq.load_dict(box_dict), spp=1)
    with pytest.raises(OSError, match=r"\.exr"):
        rendeq.write_exr(tmp_path / "x.png", r)
    with pytest.raises(ValueError, match=r"shape \(H, W, 3\)"):
        rendeq.write_exr(tmp_path / "x.exr", np.zeros((4, 4)))
    with pytest.raises(ValueError, match="different sizes"):
        rendeq.compare(r.image, r.image[:4])
    assert list(tmp_path.iterdir()) == []


def test_warnings_are_said(box_dict):
    """No silent failure: the loader's warnings and the black-image one are Python warnings and in the stats."""
    del box_dict["lights"]
    with pytest.warns(rendeq.RenderWarning, match=r"<dict>: the scene has no lights"):
        scene = rendeq.load_dict(box_dict)
    assert any("no lights" in w for w in rendeq.render(scene, spp=1).stats["warnings"])
    box_dict["lights"] = [{"type": "point", "position": [0, -2, 0], "intensity": [5, 5, 5]}]  # under the floor
    scene = rendeq.load_dict(box_dict)
    for _ in range(2):  # said for each render, once
        with pytest.warns(rendeq.RenderWarning, match=r"the image is black"):
            r = rendeq.render(scene, spp=1)
        assert r.stats["warnings"] == ["<dict>: the image is black (every pixel is 0), with an estimated error of 0"]
