"""rendeq.render (docs/python.md, "Rendering"): the render loop of `rendeq render`, its options by
the same names (typed keyword arguments, checked by the library as the CLI's are), its result as
numpy arrays and the stats JSON as a dict."""
import warnings
from typing import Callable, Optional

from . import _rendeq
from ._scene import RenderWarning, Scene, load


class RenderResult:
    """`image` and `variance` (per-pixel variance of the mean): float32 arrays H x W x 3 that own the
    render's memory (no copy); `stats`: the stats JSON of `rendeq render --stats` as a dict;
    `attributes`: the header of `rendeq render`'s EXR (the library's exr_attributes), which
    write_exr writes."""

    def __init__(self, image, variance, stats, scene, attributes=None):
        self.image = image
        self.variance = variance
        self.stats = stats
        self.scene = scene
        self.attributes = dict(attributes or {})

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


def render(scene, spp: Optional[int] = None, seed: int = 0, integrator: str = "path", sampler: str = "sobol",
           estimator: str = "mis", time: float = 0.0, target_error: float = 0.0, max_depth: int = -1,
           threads: int = 0, adaptive: bool = False, effects: str = "", kernel: str = "planned",
           lighting: Optional[str] = None, shading: Optional[str] = None, ambient: Optional[str] = None,
           tessellation: Optional[int] = None, classic_specular: Optional[bool] = None, debug_nan: bool = False,
           texture_filter: str = "auto", progress: Optional[Callable[[int, float], None]] = None,
           allow_paths=None) -> "RenderResult":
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
    handle = scene.handle()
    load_warnings = list(handle.warnings)
    # Every option by name; the library checks them all (app/render_options.hpp), with the CLI's ranges.
    out = _rendeq.render(handle, progress, integrator=integrator, estimator=estimator, sampler=sampler,
                         texture_filter=texture_filter, spp=spp, seed=seed, time=time, target_error=target_error,
                         max_depth=max_depth, threads=threads, adaptive=adaptive, debug_nan=debug_nan,
                         effects=effects, kernel=kernel, lighting=lighting, shading=shading, ambient=ambient,
                         tessellation=tessellation, classic_specular=classic_specular)
    raised = out["raised"]
    while True:
        try:
            result = None
            if out["spp"] > 0:
                result = RenderResult(out["image"], out["variance"], out["stats"], scene.name, out["attributes"])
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
