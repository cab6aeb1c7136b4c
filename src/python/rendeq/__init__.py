"""rendeq from Python (docs/python.md): load a scene, render it to numpy arrays, write EXRs, compare
images and test BRDFs, with the library the command-line tool uses.

    import rendeq
    scene = rendeq.load("scenes/cornell-box.json")
    result = rendeq.render(scene, spp=64, seed=0)
    result.image            # float32 numpy array H x W x 3, linear radiance
    rendeq.write_exr("cb.exr", result)
"""
from ._rendeq import SceneError, version
from ._scene import Scene, load, load_dict
from ._render import Interrupted, RenderResult, render
from ._scene import RenderWarning
from ._tools import brdf_names, brdf_test, compare, read_exr, write_exr
from ._converge import ConvergeResult, converge

__version__ = version
__all__ = ["Scene", "SceneError", "load", "load_dict", "render", "RenderResult", "Interrupted",
           "RenderWarning", "write_exr", "read_exr", "compare", "brdf_test", "brdf_names", "converge",
           "ConvergeResult"]
