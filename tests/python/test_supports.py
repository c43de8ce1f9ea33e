"""Support placement from Python equals the program's for the same options (fab::place_supports)."""

import csv
import io

import numpy as np
import pytest

import papercraft
from conftest import read_json


def cli_supports(run_cli, scene, out, *flags):
    run_cli("fabricate", scene, "-o", out, "--supports-only", "--no-render", "--no-times", *flags)
    summary = read_json(out / "supports.json")
    del summary["files"]
    return summary


def test_default_placement_equals_fabricate_supports_only(shelf, run_cli, tmp_path):
    loaded = papercraft.load_for_fabrication(shelf)
    placed = papercraft.place_supports(loaded)
    assert placed.summary() == cli_supports(run_cli, shelf, tmp_path / "cli")
    assert placed.steps_csv() == (tmp_path / "cli" / "support_steps.csv").read_text()
    assert placed.candidates_csv() == (tmp_path / "cli" / "candidates.csv").read_text()
    assert placed.all_stable
    assert placed.support_count == sum(m["supports"] for m in placed.models) > 0
    assert [m["name"] for m in placed.models] == loaded.model_names


def test_keyword_options_equal_the_flags(shelf, run_cli, tmp_path):
    loaded = papercraft.load_for_fabrication(shelf)
    placed = papercraft.place_supports(loaded, kD=0.4, S_min=0.02, d_m=0.004, spacing=0.03, views=["front"])
    assert placed.options.k_visibility == pytest.approx(0.6)
    assert placed.options.views == ["front"]
    flags = ["--kD", "0.4", "--s-min", "0.02", "--d-m", "0.004", "--spacing", "0.03", "--views", "front"]
    assert placed.summary() == cli_supports(run_cli, shelf, tmp_path / "cli", *flags)
    # The same through an options object.
    options = papercraft.resolve_support_options(loaded, kD=0.4, S_min=0.02, d_m=0.004, spacing=0.03, views=["front"])
    assert papercraft.place_supports(loaded, options).summary() == placed.summary()


def test_results_as_arrays(shelf):
    loaded = papercraft.load_for_fabrication(shelf)
    placed = papercraft.place_supports(loaded)
    candidates = placed.candidates
    n = len(candidates["kind"])
    assert candidates["top"].shape == (n, 3) and candidates["bottom"].shape == (n, 3)
    # Vertical prisms stand on the ground (z = 0) below their attachment point.
    vertical = np.array([k == "vertical" for k in candidates["kind"]])
    assert vertical.any()
    assert np.allclose(candidates["bottom"][vertical, 2], 0.0)
    assert np.allclose(candidates["bottom"][vertical, :2], candidates["top"][vertical, :2])
    steps = placed.steps
    chosen = np.concatenate([m["chosen"] for m in placed.models])
    assert sorted(steps["candidate"][steps["candidate"] >= 0]) == sorted(chosen)
    samples = placed.samples(0)
    assert samples["points"].shape == (len(samples["l_m"]), 3) and (samples["l_m"] > 0).all()
    rows = list(csv.DictReader(io.StringIO(placed.steps_csv())))
    assert len(rows) == len(steps["step"])


def test_visibility_maps_have_each_views_size(shelf):
    loaded = papercraft.load_for_fabrication(shelf)
    placed = papercraft.place_supports(loaded, resolution_px=128)
    maps = placed.visibility_maps(0)
    assert sorted(maps) == ["front", "side"]
    for name, view in maps.items():
        owners, rgba = view["owners"], view["rgba"]
        assert rgba.shape == owners.shape + (4,) and max(owners.shape) == 128
        # The model is seen (black, opaque) wherever its owner is model 0.
        model = owners == 0
        assert model.any()
        assert (rgba[model][:, 3] == 255).all() and (rgba[model][:, :3] == 0).all()
    with pytest.raises(papercraft.InputError, match="model 5"):
        placed.visibility_maps(5)


def test_bad_options_raise(shelf):
    loaded = papercraft.load_for_fabrication(shelf)
    with pytest.raises(papercraft.InputError, match=r"kI \+ kD: must be 1 .*not 0\.5 \+ 0\.7 = 1\.2"):
        papercraft.place_supports(loaded, kI=0.5, kD=0.7)
    with pytest.raises(papercraft.InputError, match=r"^kD 1\.5: must be in \[0, 1\]"):
        papercraft.place_supports(loaded, kD=1.5)
    with pytest.raises(TypeError, match="'k_d'.*known: .*kD"):
        papercraft.place_supports(loaded, k_d=0.5)
    with pytest.raises(papercraft.InputError, match="nowhere"):
        papercraft.place_supports(loaded, views=["nowhere"])


def test_sweep_equals_the_programs_csv(shelf, run_cli, tmp_path):
    loaded = papercraft.load_for_fabrication(shelf)
    result = papercraft.sweep(loaded, ["kD=0.2,0.6,1"])
    out = tmp_path / "sweep.csv"
    run_cli("sweep", shelf, "--param", "kD=0.2,0.6,1", "--no-times", "-o", out)
    assert result["csv"] == out.read_text()
    assert [float(r["kD"]) for r in result["rows"]] == [0.2, 0.6, 1.0]
    assert result["pools_built"] == 1
