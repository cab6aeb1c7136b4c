"""Shared fixtures of the Python module's tests (docs/python.md, "Tests"). ctest runs them with
PYTHONPATH at the build's python/ directory and RENDEQ_BINARY, RENDEQ_SOURCE_DIR set
(src/python/CMakeLists.txt). Everything they write goes into pytest's tmp_path."""
import os
import subprocess

import pytest

import rendeq

# The module under test is the build's (PYTHONPATH), not one pip installed.
if os.environ.get("PYTHONPATH"):
    assert os.path.realpath(rendeq.__file__).startswith(os.path.realpath(os.environ["PYTHONPATH"].split(":")[0])), rendeq.__file__
SOURCE_DIR = os.environ.get("RENDEQ_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BINARY = os.environ.get("RENDEQ_BINARY", os.path.join(SOURCE_DIR, "build", "rendeq"))


def scene_path(name):
    return os.path.join(SOURCE_DIR, "scenes", name)


def run_cli(*args, check=True):
    """`rendeq ARGS...`; returns the CompletedProcess (text)."""
    p = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"rendeq {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}")
    return p


@pytest.fixture
def box_dict():
    """A tiny scene: a Lambert floor under a quad light, 16x12 pixels."""
    return {
        "camera": {"type": "pinhole", "position": [0, 1, -3], "look_at": [0, 0.5, 0], "up": [0, 1, 0],
                   "fov": 45, "resolution": [16, 12]},
        "materials": {"white": {"type": "lambert", "albedo": 0.7}},
        "shapes": [{"type": "quad", "vertices": [[-2, 0, -2], [-2, 0, 2], [2, 0, 2], [2, 0, -2]],
                    "material": "white"}],
        "lights": [{"type": "point", "position": [0, 2, 0], "intensity": [5, 5, 5]}],
    }
