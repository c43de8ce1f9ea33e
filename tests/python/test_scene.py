"""Scenes from Python: loading, building by operations, meshes, and bad input as InputError."""

import json

import numpy as np
import pytest

import papercraft


def test_example_scene_matches_the_programs_info(source, run_cli):
    path = source / "data" / "scenes" / "jungle.json"
    scene = papercraft.load_scene(path)
    info = json.loads(run_cli("info", path, "--json").stdout)
    assert scene.name == info["scene"] == "jungle"
    assert scene.component_names == [c["name"] for c in info["components"]]
    for component, expected in zip(scene.components, info["components"]):
        assert len(component["faces"]) == expected["faces"]
        assert component["vertices"].shape == (expected["vertices"], 3)
        kinds = component["edge_kinds"]
        assert {k: kinds.count(k) for k in ("boundary", "crease", "fold")} == expected["edges"]
    # The jungle of §7.1 (data/scenes/README.md): 41 components, 239 faces.
    assert len(scene.components) == info["totals"]["components"] == 41
    assert scene.face_count == info["totals"]["faces"] == 239


def test_shelf_geometry_as_arrays(shelf):
    scene = papercraft.load_scene(shelf)
    assert scene.component_names == ["shelf"]
    shelf_component = scene.component("shelf")
    # A 0.2 x 0.24 m sheet creased twice and folded twice by 90 degrees: three faces.
    assert len(shelf_component["faces"]) == 3
    vertices = shelf_component["vertices"]
    assert vertices.dtype == np.float64 and vertices.shape == (8, 3)
    assert vertices[:, 0].min() == pytest.approx(0.0) and vertices[:, 0].max() == pytest.approx(0.2)
    folds = [a for a, kind in zip(shelf_component["fold_angles_rad"], shelf_component["edge_kinds"]) if kind == "fold"]
    assert sorted(folds) == pytest.approx([np.pi / 2, np.pi / 2])
    # Every triangle of the fan lies in its face; their areas add up to the sheet's.
    t = shelf_component["triangles"]
    m = shelf_component["material"]
    area = 0.5 * np.abs(np.cross(m[t[:, 1]] - m[t[:, 0]], m[t[:, 2]] - m[t[:, 0]])).sum()
    assert area == pytest.approx(0.2 * 0.24)
    assert [v["name"] for v in scene.views] == ["front", "side"]


def test_build_a_scene_by_operations_and_read_it_back():
    scene = papercraft.Scene("built")
    scene.add_component("card")
    scene.apply("card", {"op": "create_sheet", "shape": "rectangle", "width_m": 0.1, "height_m": 0.05})
    scene.apply("card", {"op": "crease", "p0": [0.05, 0], "p1": [0.05, 0.05]})
    scene.apply("card", '{"op": "fold", "edge": [0.05, 0.025], "angle_deg": 90, "direction": "valley", '
                        '"moving": [0.08, 0.025]}')
    card = scene.component("card")
    assert len(card["faces"]) == 2
    assert max(card["fold_angles_rad"]) == pytest.approx(np.pi / 2)
    # The moving half stands up: its far edge is 0.05 m above the sheet's plane.
    assert card["vertices"][:, 2].max() == pytest.approx(0.05)
    again = papercraft.parse_scene(scene.to_json(), "built.json")
    assert again.to_json() == scene.to_json()


def test_a_bad_operation_raises_input_error_with_the_librarys_message():
    scene = papercraft.Scene()
    scene.add_component("card")
    scene.apply("card", {"op": "create_sheet", "shape": "rectangle", "width_m": 0.1, "height_m": 0.05})
    with pytest.raises(papercraft.InputError) as caught:
        scene.apply("card", {"op": "fold", "edge": [0.0, 0.025], "angle_deg": 90, "direction": "valley",
                             "moving": [0.05, 0.025]})
    assert isinstance(caught.value, ValueError) and isinstance(caught.value, papercraft.Error)
    assert "boundary" in str(caught.value)


def test_a_bad_scene_file_names_the_file(tmp_path, run_cli):
    bad = tmp_path / "broken_scene.json"
    bad.write_text('{"format": "papercraft3d-scene", "version": 1, "name": "x", "components": [}')
    with pytest.raises(papercraft.InputError) as caught:
        papercraft.load_scene(bad)
    message = str(caught.value)
    assert "broken_scene.json" in message
    assert caught.value.where and caught.value.reason and message.endswith(caught.value.reason)
    # The program says the same.
    cli = run_cli("info", bad, expect=2)
    assert message in cli.stderr


def test_a_mesh_from_arrays_and_its_errors():
    vertices = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=float) * 0.05
    scene = papercraft.mesh_scene(vertices, [[0, 1, 2, 3]], name="square")
    square = scene.component("square")
    assert len(square["faces"]) == 1 and square["has_sheet"]
    with pytest.raises(papercraft.InputError, match=r"faces\[1\]: vertex index 7 is out of range \(4 vertices\)"):
        papercraft.mesh_scene(vertices, [[0, 1, 2], [0, 2, 7]], name="bad")
    with pytest.raises(papercraft.InputError, match="shape"):
        papercraft.mesh_scene(vertices[:, :2], [[0, 1, 2]])
