"""Calibration from Python (sim::calibrate) against `papercraft calibrate`."""

import numpy as np
import pytest

import papercraft
from conftest import read_json


@pytest.fixture(scope="module")
def synthetic(source):
    return source / "data" / "measurements" / "synthetic-printer-80gsm-md-cd.csv"


def test_calibration_equals_the_programs_summary(synthetic, run_cli, tmp_path):
    result = papercraft.calibrate(synthetic)
    run_cli("calibrate", synthetic, "-o", tmp_path, "--no-svg", "-q")
    assert result.summary() == read_json(tmp_path / "calibration-summary.json")


def test_synthetic_moduli_come_back(synthetic):
    # The file is SYNTHETIC: generated for assumed E_MD = 3.2 GPa, E_CD = 1.6 GPa
    # (data/measurements/README.md) with seeded reading noise, and the file's own thickness and
    # grammage: the fit alone's standard error bounds the difference.
    result = papercraft.calibrate(synthetic)
    fits = {s["direction"]: s["elastica"] for s in result.series}
    assert fits["MD"]["status"] == "converged" and fits["CD"]["status"] == "converged"
    for direction, assumed in (("MD", 3.2e9), ("CD", 1.6e9)):
        fit = fits[direction]
        assert abs(fit["young_modulus_pa"] - assumed) < 3 * fit["young_modulus_se_fit_pa"]
        assert fit["young_modulus_se_fit_pa"] < fit["young_modulus_se_pa"]
        # Eq. 4 overestimates long strips' deflection, so its fit needs a stiffer paper.
        assert fit["young_modulus_pa"] < next(s["linear"] for s in result.series if s["direction"] == direction)[
            "young_modulus_pa"]
    paper = result.paper_type(result.paper_ids[0], "calibrated")
    assert paper["name"] == "calibrated"


def test_residuals_are_the_predictions(synthetic):
    result = papercraft.calibrate(synthetic)
    series = result.series[0]
    fit = series["elastica"]
    r = fit["residuals"]
    assert len(r["measured"]) == fit["observations"]
    deflection = np.array([o == "tip_deflection" for o in r["observable"]])
    predicted = papercraft.predict("elastica", "tip_deflection", r["strip_length_m"][deflection],
                                   grammage_kg_m2=series["grammage_kg_m2"],
                                   bending_stiffness_n_m=fit["bending_stiffness_n_m"])
    # Rows share the series' grammage within rounding in the file: the fit's own predictions agree.
    assert predicted == pytest.approx(r["predicted"][deflection], rel=1e-3)
    assert (r["normalized_residual"] == (r["predicted"] - r["measured"]) / r["uncertainty"]).all()


def test_measurements_as_arrays_and_bad_rows(synthetic, tmp_path):
    data = papercraft.read_measurements(synthetic)
    rows = data.rows
    assert data.row_count == len(rows["strip_length_m"]) > 0
    assert set(rows["direction"]) == {"MD", "CD"}
    assert set(rows["provenance"]) == {"synthetic"}
    assert (rows["strip_length_m"] >= 0.03 - 1e-12).all() and (rows["strip_length_m"] <= 0.13 + 1e-12).all()
    text = synthetic.read_text().splitlines()
    header = next(i for i, line in enumerate(text) if not line.startswith("#"))
    columns = text[header].split(",")
    fields = text[header + 1].split(",")
    fields[columns.index("strip_length_mm")] = "-40"
    bad = tmp_path / "bad.csv"
    bad.write_text("\n".join(text[: header + 1] + [",".join(fields)]) + "\n")
    with pytest.raises(papercraft.InputError, match=r"bad\.csv:\d+:\d+: strip_length_mm"):
        papercraft.read_measurements(bad)
    with pytest.raises(papercraft.InputError, match="'linear' or 'elastica'"):
        papercraft.calibrate(synthetic, model="cubic")
