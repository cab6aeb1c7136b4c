"""Scenes (docs/python.md, "Scenes"): the JSON of docs/scene-format.md as Python dicts and lists,
editable, checked by the loader itself whenever it is rendered after a change."""
import copy
import json
import math
import os
import warnings

from . import _rendeq


def _plain(obj):
    """numpy scalars and arrays in a scene dict become JSON numbers and lists."""
    if hasattr(obj, "tolist"):
        return obj.tolist()
    raise TypeError(f"scene: a {type(obj).__name__} is not JSON (numbers, strings, lists, dicts)")


class Scene:
    """A loaded scene. `data` is the scene's JSON (edit it, or `camera`, `materials`, `lights`,
    `shapes`); the next render loads the edited scene with the same checks and messages as a file."""

    def __init__(self, data, name, handle, resolution=None, allow_paths=()):
        self.data = data
        self.name = name  # what the loader's messages name; relative mesh paths resolve beside it
        self.resolution = resolution
        self.allow_paths = list(allow_paths)  # directories besides name's that the scene may read
        self._handle = handle
        self._loaded_text = self._text()
        self._warn(handle.warnings)

    def _text(self):
        return json.dumps(self.data, sort_keys=True, default=_plain)

    def _warn(self, messages):
        for w in messages:
            warnings.warn(w, RenderWarning, stacklevel=4)

    def handle(self):
        """The loader's scene of the current `data` (reloaded, and so checked, if it changed)."""
        text = self._text()
        if text != self._loaded_text:
            _check_finite(self.data, self.name)
            self._handle = _rendeq.load_text(text, self.name, self.resolution, self.allow_paths)
            self._loaded_text = text
            self._warn(self._handle.warnings)
        return self._handle

    camera = property(lambda self: self.data["camera"])
    materials = property(lambda self: self.data.setdefault("materials", {}))
    lights = property(lambda self: self.data.setdefault("lights", []))
    shapes = property(lambda self: self.data.setdefault("shapes", []))
    width = property(lambda self: self.handle().width)
    height = property(lambda self: self.handle().height)
    warnings = property(lambda self: list(self.handle().warnings))

    def __repr__(self):
        return f"rendeq.Scene({self.name!r}, {self.width}x{self.height})"


class RenderWarning(UserWarning):
    """What rendeq ignores or cannot do (docs/robustness.md, "Warnings"), also in result.stats."""


def _allowed(allow_paths):
    if isinstance(allow_paths, (str, bytes, os.PathLike)):
        allow_paths = [allow_paths]
    return [os.fspath(p) for p in (allow_paths or ())]


def load(path, resolution=None, allow_paths=None):
    """Loads a scene file (JSON, with OBJ/MTL meshes) as `rendeq render` does; raises SceneError with
    the loader's message ("FILE: PLACE: PROBLEM"). `resolution`: (width, height) instead of the camera's.
    `allow_paths`: directories besides the scene's own whose files it may read (`--allow-path`)."""
    path = os.fspath(path)
    res = tuple(resolution) if resolution is not None else None
    allowed = _allowed(allow_paths)
    handle = _rendeq.load_file(path, res, allowed)
    with open(path, encoding="utf-8") as f:  # the loader has read and checked it already
        data = json.load(f)
    return Scene(data, path, handle, res, allowed)


def _non_finite(obj, pointer=""):
    """The JSON pointer of the first NaN or infinite number in obj, or None: json.dumps writes them as
    NaN and Infinity, which are not JSON (the loader would report a syntax error at that text)."""
    if isinstance(obj, float) and not math.isfinite(obj):
        return pointer or "/"
    if hasattr(obj, "tolist") and not isinstance(obj, (dict, list, tuple)):
        obj = obj.tolist()
        if isinstance(obj, float):
            return _non_finite(obj, pointer)
    items = obj.items() if isinstance(obj, dict) else enumerate(obj) if isinstance(obj, (list, tuple)) else ()
    for k, v in items:
        p = _non_finite(v, f"{pointer}/{k}")
        if p is not None:
            return p
    return None


def _check_finite(data, name):
    p = _non_finite(data)
    if p is not None:
        raise _rendeq.SceneError(f"{name}: {p}: number is not finite (NaN and infinity are not JSON numbers)")


def load_dict(data, name="<dict>", resolution=None, allow_paths=None):
    """Loads a scene from its JSON as Python dicts and lists (copied). `name` stands for the file in
    messages, and relative mesh paths resolve against its directory, the only one (with `allow_paths`)
    whose files the scene may read."""
    data = copy.deepcopy(data)
    _check_finite(data, os.fspath(name))
    res = tuple(resolution) if resolution is not None else None
    allowed = _allowed(allow_paths)
    text = json.dumps(data, sort_keys=True, default=_plain)
    return Scene(data, os.fspath(name), _rendeq.load_text(text, os.fspath(name), res, allowed), res, allowed)
