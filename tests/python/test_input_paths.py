"""Files outside what the user named (issue 29, item 4; docs/scene-format.md, "Files a scene reads"):
allow_paths= as --allow-path. Everything is made in tmp_path (the "outside" directory beside the
scene's)."""
import json

import pytest

import rendeq

TRIANGLE = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"


def scene_dict(mesh):
    return {"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "resolution": [4, 4]},
            "shapes": [{"type": "mesh", "file": mesh}],
            "lights": [{"type": "point", "position": [0, 0, 2], "intensity": 1}]}


def test_allow_paths(tmp_path):
    (tmp_path / "scene").mkdir()
    (tmp_path / "outside").mkdir()
    (tmp_path / "outside" / "m.obj").write_text(TRIANGLE)
    name = str(tmp_path / "scene" / "s.json")
    with pytest.raises(rendeq.SceneError, match="is outside the scene's directory"):
        rendeq.load_dict(scene_dict("../outside/m.obj"), name)
    scene = rendeq.load_dict(scene_dict("../outside/m.obj"), name, allow_paths=tmp_path / "outside")
    assert any(f.endswith("m.obj") for f in scene.handle().inputs)
    scene.lights[0]["intensity"] = 2  # reloaded at render, with the same allowed paths
    assert rendeq.render(scene, spp=1).image.shape == (4, 4, 3)
    path = tmp_path / "scene" / "s.json"
    path.write_text(json.dumps(scene_dict("../outside/m.obj")))
    with pytest.raises(rendeq.SceneError, match="allow others with --allow-path"):
        rendeq.load(path)
    assert rendeq.render(path, spp=1, allow_paths=[tmp_path / "outside"]).image.shape == (4, 4, 3)
