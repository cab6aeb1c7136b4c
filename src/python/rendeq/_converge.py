"""`rendeq converge` from Python (docs/python.md, "Convergence studies"): the study's results as
Python objects. The study is a sequence of whole, timed renders; it runs in the `rendeq` executable
of the same build (a child process, so its timings are exactly the CLI's and Ctrl-C stops it as it
stops the CLI), and its outputs are read back."""
import csv
import json
import os
import subprocess
import tempfile

from ._scene import Scene


def _binary():
    """The `rendeq` executable of this package: $RENDEQ_BINARY, else the package's own bin/rendeq (pip
    install, setup.py), else BUILD/rendeq beside BUILD/python (the build tree)."""
    here = os.path.dirname(__file__)
    exe = os.environ.get("RENDEQ_BINARY")
    if not exe:
        exe = os.path.join(here, "bin", "rendeq")
        if not os.path.exists(exe):
            exe = os.path.join(here, "..", "..", "rendeq")
    if not os.access(exe, os.X_OK):
        raise RuntimeError(f"converge: the rendeq executable is not at {exe} (build it, or set RENDEQ_BINARY)")
    return os.path.realpath(exe)


def _scene_file(scene):
    if isinstance(scene, Scene):
        if scene._text() != scene._loaded_text or not os.path.isfile(scene.name):
            raise ValueError("converge: the scene was edited (or not loaded from a file): save it as JSON "
                             "and pass the path (its relative mesh paths resolve beside it)")
        return scene.name
    return os.fspath(scene)


def _number(x):
    try:
        return float(x)
    except ValueError:
        return x


class ConvergeResult:
    """summary: summary.json as a dict; rows: convergence.csv as a list of dicts (numbers as float);
    table: convergence.md; plot: the bytes of convergence.png (None if it was not written);
    output: the directory the CLI wrote (None for a temporary one, removed)."""

    def __init__(self, directory, output):
        with open(os.path.join(directory, "summary.json")) as f:
            self.summary = json.load(f)
        with open(os.path.join(directory, "convergence.csv"), newline="") as f:
            self.rows = [{k: _number(v) for k, v in r.items()} for r in csv.DictReader(f)]
        with open(os.path.join(directory, "convergence.md")) as f:
            self.table = f.read()
        png = os.path.join(directory, "convergence.png")
        self.plot = open(png, "rb").read() if os.path.exists(png) else None
        self.output = output

    def __repr__(self):
        return f"rendeq.ConvergeResult({len(self.rows)} points, series {list(self.summary.get('series', {}))})"


def converge(scene, output=None, ref=None, estimators=None, integrators=None, samplers=None, max_time=None,
             max_spp=None, ref_spp=None, ref_error=None, resolution=None, seed=None, threads=None, local=True,
             local_spp=None, cwd=None):
    """`rendeq converge SCENE -o OUTPUT [options]` (docs/accuracy.md, "The convergence study"), with
    the CLI's option names and defaults (None: the CLI's default; lists for the comma lists;
    resolution as (W, H) or "WxH"). Without `output` it writes into a temporary directory and
    removes it. A reference it renders is cached in `cwd`/.cache/references, as the CLI does in its
    working directory. Raises RuntimeError with the CLI's message on an error, KeyboardInterrupt if
    the study was interrupted."""
    args = [_binary(), "converge", os.path.abspath(_scene_file(scene))]
    opts = {"--ref": ref and os.path.abspath(os.fspath(ref)), "--estimators": estimators,
            "--integrators": integrators, "--samplers": samplers, "--max-time": max_time, "--max-spp": max_spp,
            "--ref-spp": ref_spp, "--ref-error": ref_error, "--resolution": resolution, "--seed": seed,
            "--threads": threads, "--local-spp": local_spp}
    for flag, v in opts.items():
        if v is None:
            continue
        if isinstance(v, (list, tuple)):
            v = ("x" if flag == "--resolution" else ",").join(str(x) for x in v)
        args += [flag, str(v)]
    if not local:
        args.append("--no-local")
    for d in getattr(scene, "allow_paths", ()):  # a Scene loaded with allow_paths (docs/scene-format.md)
        args += ["--allow-path", os.path.abspath(d)]
    with tempfile.TemporaryDirectory(prefix="rendeq-converge-") as tmp:
        out = os.path.abspath(os.fspath(output)) if output is not None else os.path.join(tmp, "study")
        p = subprocess.run(args + ["-o", out], cwd=cwd, capture_output=True, text=True)
        if p.returncode in (130, 143):
            raise KeyboardInterrupt(f"rendeq converge was interrupted (exit {p.returncode})")
        if p.returncode != 0:
            raise RuntimeError(p.stderr.strip() or f"rendeq converge: exit {p.returncode}")
        return ConvergeResult(out, output and out)
