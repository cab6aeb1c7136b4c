"""rendeq.render (docs/python.md, "Rendering"): the render loop of `rendeq render`, its options by
the same names, its result as numpy arrays and the stats JSON as a dict."""
import json
import numbers
import os
import warnings

from . import _rendeq
from ._scene import RenderWarning, Scene, load


class RenderResult:
    """`image` and `variance` (per-pixel variance of the mean): float32 arrays H x W x 3 that own the
    render's memory (no copy); `stats`: the stats JSON of `rendeq render --stats` as a dict."""

    def __init__(self, image, variance, stats, scene):
        self.image = image
        self.variance = variance
        self.stats = stats
        self.scene = scene

    spp = property(lambda self: self.stats["spp"])

    def __repr__(self):
        h, w, _ = self.image.shape
        return f"rendeq.RenderResult({w}x{h}, {self.spp} spp, {self.stats['stop_reason']})"


class Interrupted(KeyboardInterrupt):
    """Ctrl-C (or a KeyboardInterrupt from the progress callback) during a render: the render stopped
    after the current pass; `result` is what it had (None if the first pass was not finished)."""

    def __init__(self, result):
        self.result = result
        what = f"at {result.spp} spp (the partial result is .result)" if result else "before the first pass finished"
        super().__init__(f"render interrupted {what}")


_OPTIONS = ("integrator", "estimator", "sampler", "texture_filter", "spp", "seed", "time", "target_error", "max_depth",
            "threads", "adaptive", "debug_nan", "effects", "kernel", "lighting", "shading", "ambient",
            "tessellation", "classic_specular")


# The integer options and their ranges (the CLI's: docs/rendering.md); checked here, so that a value
# pybind11 cannot convert (2**40, -1 for the seed) or a bool (True is an int in Python) is a
# ValueError naming the option, not a TypeError about the binding's signature.
_INTEGERS = {"spp": (1, 1 << 24, "[1, 2^24]"), "seed": (0, (1 << 64) - 1, "[0, 2^64 - 1]"),
             "max_depth": (-1, 1 << 20, "[-1, 2^20]"), "threads": (0, 4096, "[0, 4096]"),
             "tessellation": (0, 1024, "[0, 1024]")}


def _check_integer(name, value):
    if value is None:
        return
    lo, hi, text = _INTEGERS[name]
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name} must be an integer in {text}, got {value!r}")
    if not lo <= value <= hi:
        raise ValueError(f"{name} must be in {text}, got {value}")


def render(scene, spp=None, seed=0, integrator="path", sampler="sobol", estimator="mis", time=0.0,
           target_error=0.0, max_depth=-1, threads=0, adaptive=False, effects="", kernel="planned",
           lighting=None, shading=None, ambient=None, tessellation=None, classic_specular=None,
           debug_nan=False, texture_filter="auto", progress=None, allow_paths=None):
    """Renders `scene` (a Scene or a scene file's path). The options are `rendeq render`'s
    (docs/rendering.md): spp (default 16; the most with time/target_error), seed, integrator
    ("path", "direct", "local", "bdpt", "lighttrace" or "auto": docs/bdpt.md), sampler ("sobol",
    "independent"), texture_filter ("auto",
    "bilinear", "trilinear"), ...; the local models take
    lighting, shading, ambient, tessellation, classic_specular. `progress(spp, seconds)` is called
    after each pass; what it raises stops the render. The GIL is released while rendering.
    `allow_paths`: for a scene given by its path, as load()'s."""
    if not isinstance(scene, Scene):
        scene = load(scene, allow_paths=allow_paths)
    elif allow_paths is not None:
        raise ValueError("render: allow_paths applies to a scene given by its path (load() takes it for a Scene)")
    opts = _rendeq.RenderOptions()
    given = locals()
    for name in _OPTIONS:
        if name in _INTEGERS:
            _check_integer(name, given[name])
        setattr(opts, name, given[name])
    handle = scene.handle()
    load_warnings = list(handle.warnings)
    out = _rendeq.render(handle, opts, progress)
    raised = out["raised"]
    while True:
        try:
            result = None
            if out["spp"] > 0:
                stats = json.loads(out["stats"])
                result = RenderResult(out["image"], out["variance"], stats, scene.name)
            break
        except KeyboardInterrupt:
            # A further Ctrl-C while the partial result is assembled is the same request as the one
            # that stopped the render: assemble it again (a plain KeyboardInterrupt would lose it).
            if not isinstance(raised, KeyboardInterrupt):
                raise
    if result is not None:
        for w in result.stats["warnings"][len(load_warnings):]:  # said at load already: the rest
            warnings.warn(w, RenderWarning, stacklevel=2)
    if isinstance(raised, KeyboardInterrupt):
        raise Interrupted(result) from raised
    if raised is not None:
        raised.partial_result = result
        raise raised
    return result
