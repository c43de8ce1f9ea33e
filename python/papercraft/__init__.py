"""PaperCraft3D's libraries from Python (docs/python.md).

Thin bindings over the library entry points (docs/architecture.md): scenes loaded, parsed,
built by operations or imported from meshes; supports placed by the greedy search of Eq. 11
(PaperCraft3D §6.1) with any options; sweeps of settings; unfolding and layout (§6.2-6.4); the
calibration of paper types from cantilever measurements (§5.3); the shell-model simulation and
the verification as built. Results are Python objects with NumPy arrays; bad input raises
InputError (a ValueError) with the library's message; outcomes such as "not stable" are values.
"""

from ._papercraft import (  # noqa: F401  (the package's API)
    Calibration,
    Error,
    InputError,
    InvariantError,
    Layout,
    LoadedScene,
    Measurements,
    Placement,
    Scene,
    Simulation,
    SupportOptions,
    Verification,
    calibrate,
    import_mesh,
    load_for_fabrication,
    load_scene,
    mesh_scene,
    parse_measurements,
    parse_scene,
    place_supports,
    predict,
    print_supported_scene,
    read_measurements,
    resolve_support_options,
    simulate,
    sweep,
    unfold,
    verify,
)


__all__ = [name for name in dir() if not name.startswith("_")]
