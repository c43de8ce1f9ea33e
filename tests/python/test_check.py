"""The shell-model simulation and the verification from Python, against the program's files."""

import csv
import io

import numpy as np
import pytest

import papercraft
from conftest import read_json


@pytest.fixture(scope="module")
def loaded(shelf):
    return papercraft.load_for_fabrication(shelf)


def test_simulation_equals_the_programs(loaded, shelf, run_cli, tmp_path):
    simulation = papercraft.simulate(loaded, mesh_size_m=0.02, buckling=False, show_progress=False)
    run_cli("simulate", shelf, "-o", tmp_path, "--no-render", "--no-times", "--mesh-size", "0.02", "--no-buckling")
    cli = read_json(tmp_path / "simulate.json")
    del cli["files"]
    assert simulation.summary() == cli
    assert simulation.deformation_csv() == (tmp_path / "shelf_deformation.csv").read_text()


def test_per_sample_d_and_sag_as_arrays(loaded):
    simulation = papercraft.simulate(loaded, mesh_size_m=0.02, buckling=False, show_progress=False)
    samples = simulation.samples
    n = len(samples["sample"])
    assert n > 0 and samples["position"].shape == (n, 3)
    # Eq. 6's term lies in [-1, 1]; the search's d_D is the smaller of the supports' and the fold's.
    assert ((samples["d_d"] >= -1) & (samples["d_d"] <= 1)).all()
    assert np.array_equal(samples["d_d"], np.minimum(samples["d_d_supports"], samples["d_d_fold"]))
    rows = list(csv.DictReader(io.StringIO(simulation.deformation_csv())))
    assert len(rows) == n
    assert [float(r["shell_sag_m"]) for r in rows] == pytest.approx(samples["shell_sag_m"].tolist(), rel=0, abs=0)
    # The largest sag is the largest downward displacement of the parts' nodes.
    assert simulation.parts
    assert simulation.largest_sag_m == pytest.approx(-min(p["displacements_m"][:, 2].min() for p in simulation.parts))


def test_verification_equals_the_programs(loaded, shelf, run_cli, tmp_path):
    verification = papercraft.verify(loaded, mesh_size_m=0.02, show_progress=False)
    status = 0 if verification.all_verified else 3
    run_cli("verify", shelf, "--place", "-o", tmp_path, "--no-render", "--no-times", "--mesh-size", "0.02",
            expect=status)
    cli = read_json(tmp_path / "verify.json")
    del cli["files"]
    assert verification.summary() == cli
    assert [m["verdict"] for m in verification.models] == [m["verdict"] for m in cli["models"]]
    # One failure code per node of the shell model: 0, or a verdict's code.
    assert len(verification.failing) >= sum(len(p["vertices"]) for p in verification.parts)
    assert set(np.unique(verification.failing)) <= {0.0, 1.0, 2.0, 3.0, 4.0}


def test_check_errors(loaded):
    with pytest.raises(papercraft.InputError, match="mesh"):
        papercraft.simulate(loaded, mesh_size_m=-1.0)
    with pytest.raises(papercraft.InputError, match="sometimes"):
        papercraft.verify(loaded, nonlinear="sometimes")
