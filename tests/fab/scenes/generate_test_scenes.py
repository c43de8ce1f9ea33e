#!/usr/bin/python3
"""Writes the small scenes the support-placement tests compute by hand (tests/fab/test_supports.cpp).

Each is modelled with the kernel's operations, as the example scenes are (it reuses the parts of
data/scenes/generate_examples.py). Run with Debian's /usr/bin/python3:
    tests/fab/scenes/generate_test_scenes.py
The figures the tests expect are worked out in the comments below and in the tests.
"""

import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "data", "scenes"))
import generate_examples as g  # noqa: E402

GROUND = {"height_m": 0.0, "center_m": [0.1, 0.0], "size_m": [0.8, 0.8], "color": [0.86, 0.86, 0.84]}
TABLE_Z = 0.0601  # the legs hang a pin gap (0.1 mm) under the top: their feet rest on z = 0


def table(legs):
    """A 20 x 20 cm sheet on box legs (2 x 2 x 6 cm, printed side out) glued under it, each leg's
    centre `inset` from two edges. Every leg's bottom face rests on the ground."""
    top = 0.2
    inset = 0.02
    corners = [(inset, inset), (top - inset, inset), (inset, top - inset), (top - inset, top - inset)]
    comps = [g.component("top", [g.rect(top, top), g.transform(translate=(0, 0, TABLE_Z))],
                         color=(0.8, 0.6, 0.4))]
    pins = []
    for k in legs:
        name = "leg_%d" % (k + 1)
        comps.append(g.component(name, g.box_out(0.02, 0.02, 0.06), color=(0.6, 0.4, 0.3)))
        # The leg's top glued by its front (up) to the top's underside: a on b's back side (flip),
        # front first (front_down), so the normals stay aligned and the box hangs below.
        pins.append(g.pin(name, g.box_faces(0.02, 0.02, 0.06)["top"], "top", corners[k], flip=True,
                          front_down=True))
    views = [g.view("front", (0.1, -0.6, 0.25), (0.1, 0.1, 0.03), size=(512, 384)),
             g.view("above", (0.1, 0.1, 0.7), (0.1, 0.1, 0.0), up=(0, 1, 0), size=(512, 512))]
    return comps, pins, views


def shelf(name="shelf"):
    """A wall 20 cm wide and 10 cm tall standing on a 2 cm glue flap (y in [0, 0.02], z = 0), with a
    12 cm shelf folded towards its front (-y) at the top: the shelf spans y in [-0.10, 0.02] at
    z = 0.10. Eq. 3: faces flap 0.004 m2 at y = 0.01, wall 0.02 m2 at y = 0.02, shelf 0.024 m2 at
    y = -0.04, so c(m) has y = -0.00052 / 0.048 = -0.010833 m, x = 0.1 m; the base is the flap
    (centroid y = 0.01), so S = 0.020833 m and the centre of mass lies 0.010833 m outside it."""
    return g.component(name, [g.rect(0.2, 0.24),
                              g.crease((0, 0.02), (0.2, 0.02)),
                              g.crease((0, 0.12), (0.2, 0.12)),
                              g.fold((0.1, 0.02), 90, moving=(0.1, 0.07)),
                              g.fold((0.1, 0.12), 90, moving=(0.1, 0.18))],
                       color=(0.9, 0.85, 0.6))


def scene(name, description, views, components, assembly):
    s = g.scene(name, description, GROUND, views, [], components, assembly)
    return s


def main():
    comps, pins, views = table([0, 1, 2, 3])
    out = {
        "table.json": scene("table", "Test scene: a 20 x 20 cm sheet on four box legs (synthetic, for hand-computed "
                            "stability).", views, comps, pins),
    }
    comps3, pins3, _ = table([0, 1, 2])
    out["table_three_legs.json"] = scene("table_three_legs", "Test scene: the table with its fourth leg (far right) "
                                         "missing.", views, comps3, pins3)
    shelf_views = [g.view("front", (0.1, -0.6, 0.25), (0.1, 0.0, 0.06), size=(512, 384)),
                   g.view("side", (0.7, -0.2, 0.05), (0.1, -0.04, 0.05), size=(512, 384))]
    out["shelf.json"] = scene("shelf", "Test scene: a cantilevered shelf on a wall standing on a glue flap.",
                              shelf_views, [shelf()], [])
    # The shelf behind a screen: a second wall (40 x 11.5 cm on a 2 cm flap) at y = -0.14 in front
    # of it hides everything under the shelf from `front`, but not from `side`.
    screen = g.component("screen", g.wall_with_flap(0.4, 0.135, 0.02) +
                         [g.transform(rotate_deg=180, axis=(0, 0, 1), pivot=(0, 0, 0), translate=(0.3, -0.12, 0.0))],
                         color=(0.3, 0.5, 0.7))
    out["shelf_behind_screen.json"] = scene("shelf_behind_screen", "Test scene: the shelf with a screen in front of "
                                            "it that hides its underside from the front view.",
                                            shelf_views, [shelf(), screen], [])
    # A lid floating 10 cm above a closed box (20 x 20 x 10 cm, resting on its bottom): nothing of
    # the lid touches the ground, and every prism from it would pass through the box.
    box = g.component("box", g.box_out(0.2, 0.2, 0.1) + [g.transform(translate=(0.0, -0.1, 0.1))],
                      color=(0.7, 0.7, 0.7))
    lid = g.component("lid", [g.rect(0.1, 0.1), g.transform(translate=(0.05, -0.05, 0.2))], color=(0.9, 0.3, 0.3))
    out["floating_lid.json"] = scene("floating_lid", "Test scene: a lid floating above a box, which no support "
                                     "can reach the ground from.", shelf_views, [box, lid], [])
    # A 20 mm strip rising at 10 degrees for 60 mm from an 80 mm flap on the ground, with no
    # support: a cantilever clamped along the crease (Eq. 4's setting), which sags about 6 mm at its
    # tip in printer paper, more than d_m = 3 mm (check/verify.hpp's tests). Eq. 3: the flap's 80 x
    # 20 mm centred 40 mm from its end, the strip's 60 x 20 mm centred 80 + 30 cos 10 = 109.54 mm
    # out, so c(m) lies 69.80 mm out, inside the flap (stable: the verdict is the sag alone).
    strip = g.component("strip", [g.rect(0.02, 0.14), g.crease((0, 0.08), (0.02, 0.08)),
                                  g.fold((0.01, 0.08), 10, moving=(0.01, 0.11))], color=(0.9, 0.85, 0.6))
    out["cantilever_strip.json"] = scene("cantilever_strip", "Test scene: a strip rising at 10 degrees from a flap "
                                         "on the ground, with nothing under it.",
                                         [g.view("close", (0.12, 0.02, 0.06), (0.01, 0.1, 0.005), size=(512, 384))],
                                         [strip], [])
    # A leaf on a stalk (synthetic): a 20 mm strip with a 60 mm flap on the ground, a 30 mm stalk
    # rising at 60 degrees from it (fold 1, along y = 0.06, z = 0) and a 40 mm leaf folded back
    # down by 50 degrees at the stalk's top (fold 2, along y = 0.075, z = 0.025981), so rising at
    # 10 degrees. The leaf is cantilevered from fold 2; what holds fold 2 is the stalk, held by
    # fold 1 and the flap. D's fold rules differ on the stalk: fold 2's far side from the stalk is
    # the free leaf (docs/supports.md, "Folds as line supports").
    leaf = g.component("leaf", [g.rect(0.02, 0.13), g.crease((0, 0.06), (0.02, 0.06)), g.crease((0, 0.09), (0.02, 0.09)),
                                g.fold((0.01, 0.06), 60, moving=(0.01, 0.08)),
                                g.fold((0.01, 0.09), -50, moving=(0.01, 0.11))], color=(0.3, 0.7, 0.3))
    out["leaf_on_stalk.json"] = scene("leaf_on_stalk", "Test scene: a leaf folded off a stalk that rises from a flap "
                                      "on the ground (synthetic).",
                                      [g.view("side", (0.3, 0.07, 0.05), (0.01, 0.07, 0.02), size=(512, 384))],
                                      [leaf], [])
    for file_name, data in out.items():
        path = os.path.join(HERE, file_name)
        text = json.dumps(data, indent=1) + "\n"
        with open(path + ".tmp", "w") as f:
            f.write(text)
        os.replace(path + ".tmp", path)
        print("wrote", path)


if __name__ == "__main__":
    main()
