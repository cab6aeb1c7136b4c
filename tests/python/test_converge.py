"""rendeq.converge gives the CLI's study as Python objects (docs/python.md, "Convergence studies")."""
import json

import pytest

import rendeq
from conftest import run_cli


def _deterministic(summary):
    """The parts of summary.json that do not depend on timing: which series, estimators, samplers,
    the spp of their points' sweep and the study's parameters."""
    return ({k: (v["estimator"], v["sampler"]) for k, v in summary["series"].items()}, summary["study"]["max_spp"],
            summary["resolution"])


@pytest.fixture
def study_files(tmp_path, box_dict):
    scene = tmp_path / "box.json"
    scene.write_text(json.dumps(box_dict))
    ref = tmp_path / "ref.exr"
    run_cli("render", scene, "--spp", "256", "--variance", "-q", "-o", ref)
    return scene, ref


def test_converge_equals_cli(tmp_path, study_files):
    scene, ref = study_files
    opts = ["--ref", ref, "--estimators", "mis,nee", "--max-spp", "8", "--max-time", "5", "--no-local"]
    run_cli("converge", scene, "-o", tmp_path / "cli", *opts, check=True)
    cli = json.loads((tmp_path / "cli" / "summary.json").read_text())
    r = rendeq.converge(scene, ref=ref, estimators=["mis", "nee"], max_spp=8, max_time=5, local=False, cwd=tmp_path)
    assert r.output is None and r.plot and r.plot[:4] == b"\x89PNG"
    assert _deterministic(r.summary) == _deterministic(cli)
    assert {row["series"] for row in r.rows} == {"mis", "nee"}
    assert sorted({row["spp"] for row in r.rows}) == [1.0, 2.0, 4.0, 8.0]
    assert all(row["rel_rmse"] > 0 for row in r.rows) and "| mis |" in r.table
    # A named output directory is kept, with the CLI's files.
    kept = rendeq.converge(rendeq.load(str(scene)), output=tmp_path / "kept", ref=ref, max_spp=2, local=False,
                           cwd=tmp_path)
    assert kept.output == str(tmp_path / "kept") and (tmp_path / "kept" / "convergence.csv").exists()


def test_converge_errors(tmp_path, study_files, box_dict):
    scene, ref = study_files
    with pytest.raises(RuntimeError, match="nosuch.json"):
        rendeq.converge(tmp_path / "nosuch.json", ref=ref, cwd=tmp_path)
    with pytest.raises(RuntimeError, match="estimator"):
        rendeq.converge(scene, ref=ref, estimators=["nope"], cwd=tmp_path)
    edited = rendeq.load(str(scene))
    edited.materials["white"]["albedo"] = 0.5
    with pytest.raises(ValueError, match="edited"):
        rendeq.converge(edited, ref=ref, cwd=tmp_path)
