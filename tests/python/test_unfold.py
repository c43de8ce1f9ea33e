"""Unfolding and layout from Python (fab::unfold_and_pack), against the program's layout.json."""

import numpy as np
import pytest

import papercraft
from conftest import read_json

# A closed cube of side 5 cm, outward quads.
CUBE_VERTICES = 0.05 * np.array(
    [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], dtype=float)
CUBE_FACES = [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]]


def test_cube_unfolds_into_six_faces_on_one_sheet():
    scene = papercraft.mesh_scene(CUBE_VERTICES, CUBE_FACES, name="cube")
    layout = papercraft.unfold(scene)
    assert layout.check() == ""
    assert layout.face_count == 6
    assert sum(len(p["faces"]) for p in layout.pieces) == 6
    assert layout.sheet_count == 1
    # Paper is not stretched: six 50 x 50 mm squares.
    assert layout.total_area_mm2 == pytest.approx(6 * 50.0 * 50.0)
    for piece in layout.pieces:
        v = piece["sheet_vertices_mm"]
        assert v.shape == piece["vertices_mm"].shape
        # Inside the printable area of a letter sheet with 10 mm margins.
        assert (v[:, 0] >= 10.0 - 1e-9).all() and (v[:, 0] <= 215.9 - 10.0 + 1e-9).all()
        assert (v[:, 1] >= 10.0 - 1e-9).all() and (v[:, 1] <= 279.4 - 10.0 + 1e-9).all()
        for face in piece["faces"]:
            corners = piece["vertices_mm"][face]
            edges = np.linalg.norm(np.roll(corners, -1, axis=0) - corners, axis=1)
            assert edges == pytest.approx([50.0] * 4)
    # A cube unfolds with 5 folds and 7 cut edges (12 edges); each cut edge gets a pair of guides.
    folds = sum(p["folds"] for p in layout.pieces)
    cuts = sum(p["cut_edges"] for p in layout.pieces) // 2
    assert folds + cuts == 12
    assert layout.guide_pairs >= cuts


def test_unfold_equals_the_programs_layout(tmp_path, run_cli):
    obj = tmp_path / "cube.obj"
    obj.write_text("".join(f"v {x} {y} {z}\n" for x, y, z in CUBE_VERTICES)
                   + "".join("f " + " ".join(str(i + 1) for i in f) + "\n" for f in CUBE_FACES))
    run_cli("unfold", obj, "-o", tmp_path / "out", "--format", "none")
    cli = read_json(tmp_path / "out" / "layout.json")
    layout = papercraft.unfold(papercraft.import_mesh(obj))
    mine = layout.to_json()
    assert mine["sheets"] == cli["sheets"]
    assert mine["pieces"] == cli["pieces"]


def test_scale_and_bad_paper(shelf):
    scene = papercraft.load_scene(shelf)
    half = papercraft.unfold(scene, scale=0.5, tabs=False)
    full = papercraft.unfold(scene, scale=1.0, tabs=False)
    assert half.total_area_mm2 == pytest.approx(full.total_area_mm2 / 4)
    assert half.guide_pairs == 0
    with pytest.raises(papercraft.InputError, match="b5"):
        papercraft.unfold(scene, paper="b5")


def test_supported_scene_printed_as_fabricate_prints_it(shelf, run_cli, tmp_path):
    loaded = papercraft.load_for_fabrication(shelf)
    placed = papercraft.place_supports(loaded)
    printed = papercraft.print_supported_scene(placed)
    run_cli("fabricate", shelf, "-o", tmp_path / "fab", "--no-render", "--no-times")
    cli = read_json(tmp_path / "fab" / "layout.json")
    assert printed.to_json()["pieces"] == cli["pieces"]
    assert printed.assembly_steps == len(read_json(tmp_path / "fab" / "assembly.json")["steps"])
