"""Python arguments (issue 29): integer options out of range or of the wrong type are ValueErrors
naming the option; a NaN in a scene dict names its key; the render's own warnings are RenderWarnings."""
import math

import pytest

import rendeq


@pytest.mark.parametrize("kw,match", [
    (dict(spp=2**40), r"spp must be in \[1, 2\^24\], got 1099511627776"),
    (dict(spp=True), r"spp must be an integer in \[1, 2\^24\], got True"),
    (dict(spp=2.0), r"spp must be an integer"),
    (dict(seed=-1), r"seed must be in \[0, 2\^64 - 1\], got -1"),
    (dict(seed=2**64), r"seed must be in \[0, 2\^64 - 1\]"),
    (dict(seed=False), r"seed must be an integer"),
    (dict(max_depth=2**40), r"max_depth must be in \[-1, 2\^20\]"),
    (dict(threads=-1), r"threads must be in \[0, 4096\]"),
])
def test_integer_options_are_value_errors(box_dict, kw, match):
    scene = rendeq.load_dict(box_dict)
    with pytest.raises(ValueError, match=match):
        rendeq.render(scene, **kw)


def test_largest_seed_renders(box_dict):
    assert rendeq.render(rendeq.load_dict(box_dict), spp=1, seed=2**64 - 1).spp == 1


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_nan_in_dict_names_the_key(box_dict, value):
    box_dict["lights"][0]["intensity"][1] = value
    with pytest.raises(rendeq.SceneError, match=r"^<dict>: /lights/0/intensity/1: number is not finite"):
        rendeq.load_dict(box_dict)
    # The same after an edit of a loaded scene.
    box_dict["lights"][0]["intensity"][1] = 5
    scene = rendeq.load_dict(box_dict)
    scene.materials["white"]["albedo"] = value
    with pytest.raises(rendeq.SceneError, match=r"^<dict>: /materials/white/albedo: number is not finite"):
        rendeq.render(scene, spp=1)


def test_local_model_warnings_are_render_warnings(box_dict):
    """What the local models cannot render (a transmitting material) is said, as by the CLI."""
    box_dict["materials"]["white"] = {"type": "dielectric", "ior": 1.5}
    scene = rendeq.load_dict(box_dict)
    with pytest.warns(rendeq.RenderWarning, match=r"material 'white' \(dielectric\) transmits"):
        r = rendeq.render(scene, spp=1, integrator="local")
    assert any("transmits" in w for w in r.stats["warnings"])
