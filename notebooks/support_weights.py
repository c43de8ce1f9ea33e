# %% [markdown]
# # Support weights: what kD (with kI = 1 − kD) does to the hidden supports
#
# PaperCraft3D §5.3 scores a candidate support by kI · I + kD · D (visibility from the key views
# and the deformation it removes, Eq. 6–8) and adds the best one until every model is stable
# (S ≤ S_min, §5.2). This notebook runs `papercraft sweep` over kD on a scene, reads its CSV and
# plots, against kD, the number of supports, the mean visibility I and deformation D of the
# chosen supports, and the largest stability figure S against S_min.
#
# A plain Python file in the "percent" format (`# %%` cells): Jupyter (with jupytext), VS Code and
# Spyder open it as a notebook; `/usr/bin/python3 notebooks/support_weights.py` runs it whole
# (Debian's interpreter: python3-matplotlib from apt). Settings come from the environment:
#
# | variable | default | |
# |---|---|---|
# | `PAPERCRAFT` | `build/bin/papercraft` | the program |
# | `SCENE` | `data/scenes/jungle.json` | the scene swept |
# | `KD` | `0:1:0.1` | the kD values, `START:STOP:STEP` or `V1,V2,...` |
# | `OUT` | `out/notebooks/support_weights` | where the CSV and the figure go |
#
# Nothing here is measured paper: the figures are the program's own, for the scene's paper type.

# %%
import csv
import math
import os
import pathlib
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt

ROOT = pathlib.Path(__file__).resolve().parent.parent
PAPERCRAFT = pathlib.Path(os.environ.get("PAPERCRAFT", ROOT / "build" / "bin" / "papercraft"))
SCENE = pathlib.Path(os.environ.get("SCENE", ROOT / "data" / "scenes" / "jungle.json"))
KD = os.environ.get("KD", "0:1:0.1")
OUT = pathlib.Path(os.environ.get("OUT", ROOT / "out" / "notebooks" / "support_weights"))
OUT.mkdir(parents=True, exist_ok=True)
if not PAPERCRAFT.exists():
    sys.exit(f"support_weights: no program at {PAPERCRAFT} (build it, or set PAPERCRAFT)")

# %% [markdown]
# ## The sweep
# One candidate pool serves every setting (kI and kD do not change it), so the sweep costs little
# more than one search; the program prints its progress.

# %%
csv_path = OUT / "sweep.csv"
subprocess.run([str(PAPERCRAFT), "sweep", str(SCENE), "--param", f"kD={KD}", "-o", str(csv_path)], check=True)
with open(csv_path, newline="") as f:
    rows = list(csv.DictReader(f))
if not rows:
    sys.exit(f"support_weights: {csv_path} has no rows")


def column(name, kind=float):
    values = []
    for i, row in enumerate(rows):
        text = row.get(name)
        if text is None:
            sys.exit(f"support_weights: {csv_path} has no column '{name}'")
        try:
            values.append(kind(text))
        except ValueError:
            sys.exit(f"support_weights: {csv_path} row {i + 2}: '{name}' is '{text}', not a number")
    return values


kd = column("kD")
supports = column("supports", int)
visibility = column("visibility_mean")
deformation = column("deformation_mean")
stability = column("stability_max_m")
s_min = column("s_min_m")
models = column("models", int)
stable_models = column("stable_models", int)
stable = [row["status"] == "stable" for row in rows]
# The CSV's own consistency: kI + kD = 1 on every row, S within S_min where the row says stable.
for i, row in enumerate(rows):
    if not math.isclose(float(row["k_visibility"]) + kd[i], 1.0, abs_tol=1e-12):
        sys.exit(f"support_weights: row {i + 2}: kI + kD is not 1")
    if stable[i] and stability[i] > s_min[i] * (1 + 1e-12):
        sys.exit(f"support_weights: row {i + 2}: 'stable' with S = {stability[i]} above S_min = {s_min[i]}")

# %% [markdown]
# ## The table

# %%
print(f"{'kD':>5} {'supports':>8} {'mean I':>8} {'mean D':>9} {'max S (mm)':>10} {'stable':>7}  status")
for i in range(len(rows)):
    print(f"{kd[i]:5.2f} {supports[i]:8d} {visibility[i]:8.4f} {deformation[i]:9.4f} {1000 * stability[i]:10.3f} "
          f"{stable_models[i]:>3d}/{models[i]:<3d}  {rows[i]['status']}")

# %% [markdown]
# ## The figure
# Settings where the search stopped before every model was stable (`status` "incomplete"; the
# CSV's `reasons` say which model and why: at their own full size the example scenes each keep a
# model with sample points farther than l_m from every support, docs/supports.md §3) are drawn
# hollow.

# %%
fig, axes = plt.subplots(2, 2, figsize=(9, 6.5), sharex=True)
series = [
    (axes[0][0], supports, "supports", None),
    (axes[0][1], visibility, "mean visibility I of the supports", None),
    (axes[1][0], deformation, "mean deformation term D", None),
    (axes[1][1], [1000 * s for s in stability], "largest S (mm)", [1000 * s for s in s_min]),
]
for ax, values, label, limit in series:
    ax.plot(kd, values, color="0.6", linewidth=1)
    ax.scatter([k for k, ok in zip(kd, stable) if ok], [v for v, ok in zip(values, stable) if ok], color="tab:blue", zorder=3)
    ax.scatter([k for k, ok in zip(kd, stable) if not ok], [v for v, ok in zip(values, stable) if not ok],
               facecolors="none", edgecolors="tab:red", zorder=3)
    if limit is not None:
        ax.plot(kd, limit, color="tab:red", linestyle="--", linewidth=1, label="S_min")
        ax.legend(loc="best")
    ax.set_ylabel(label)
    ax.grid(True, linewidth=0.3)
for ax in axes[1]:
    ax.set_xlabel("kD (kI = 1 − kD)")
fig.suptitle(f"{SCENE.name}: supports against the weights (papercraft sweep)")
fig.tight_layout()
figure = OUT / "support_weights.png"
fig.savefig(str(figure) + ".tmp.png", dpi=120)
os.replace(str(figure) + ".tmp.png", figure)  # no half-written figure
print(f"wrote {csv_path} and {figure}")
