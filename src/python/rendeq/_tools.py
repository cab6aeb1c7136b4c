"""EXR files, `rendeq compare` and `rendeq brdf-test` from Python (docs/python.md, "Images and tools")."""
import os

from . import _rendeq
from ._render import RenderResult


def write_exr(path, result, variance=True, attributes=None):
    """Writes a RenderResult (with its variance layer unless variance=False, and the CLI's header) or
    an H x W x 3 array as a linear float32 EXR, atomically (docs/rendering.md)."""
    if isinstance(result, RenderResult):
        attrs = dict(result.attributes)
        var = result.variance if variance else None
        image = result.image
    else:
        attrs, var, image = {}, None, result
    attrs.update(attributes or {})
    _rendeq.write_exr(os.fspath(path), image, var, attrs)


def read_exr(path, layer="", attributes=False):
    """The R, G, B channels of an EXR (layer "variance." for variance.R/G/B) as float32 H x W x 3;
    with attributes=True, (image, the header's string attributes)."""
    out = _rendeq.read_exr(os.fspath(path), layer)
    return (out["image"], out["attributes"]) if attributes else out["image"]


def _image(x):
    if isinstance(x, RenderResult):
        return x.image
    if isinstance(x, (str, os.PathLike)):
        return read_exr(x)
    return x


def compare(a, b, heatmap=None, heatmap_max=None):
    """The metrics of `rendeq compare A B --json` (docs/local-models.md, "Comparing images") of image a
    against reference b (each a RenderResult, an array or an EXR path) as a dict; `heatmap`: also
    write the error map PNG there."""
    js = _rendeq.compare(_image(a), _image(b), os.fspath(heatmap) if heatmap else "", float(heatmap_max or 0.0))
    for key, x in (("image", a), ("reference", b)):
        if isinstance(x, (str, os.PathLike)):
            js[key] = os.fspath(x)
    return js


def brdf_names():
    """The BRDFs of the list (include/rendeq/bsdf/list.hpp)."""
    return list(_rendeq.bsdf_names())


def brdf_test(brdf, theta=None, samples=100000, seed=1, **params):
    """`rendeq brdf-test --brdf BRDF [--param k=v ...] [--theta ...]` (docs/brdf-tests.md): the results
    JSON of its --json as a dict ("pass": every case passed). Parameters by name, a number or
    r, g, b; without any, the BRDF's test grid."""
    p = {k: [float(x) for x in (v if hasattr(v, "__len__") else [v])] for k, v in params.items()}
    thetas = [] if theta is None else [float(t) for t in (theta if hasattr(theta, "__len__") else [theta])]
    return _rendeq.brdf_test(brdf, p, thetas, int(samples), int(seed))
