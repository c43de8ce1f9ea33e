"""Runs notebooks/support_weights.py on a small scene and checks what it wrote: the sweep's CSV
(one row per kD asked for, kI = 1 - kD), the printed table, and a PNG figure of the expected size.

    check_support_weights.py NOTEBOOK PAPERCRAFT SCENE OUT_DIR
"""
import csv
import os
import pathlib
import shutil
import struct
import subprocess
import sys

notebook, papercraft, scene, out = sys.argv[1:5]
out = pathlib.Path(out)
shutil.rmtree(out, ignore_errors=True)
env = dict(os.environ, PAPERCRAFT=papercraft, SCENE=scene, KD="0.2,0.6,1", OUT=str(out))
run = subprocess.run([sys.executable, notebook], env=env, capture_output=True, text=True)
print(run.stdout)
print(run.stderr, file=sys.stderr)
failures = []
if run.returncode != 0:
    sys.exit(f"the notebook exited {run.returncode}")

with open(out / "sweep.csv", newline="") as f:
    rows = list(csv.DictReader(f))
if [float(r["kD"]) for r in rows] != [0.2, 0.6, 1.0]:
    failures.append(f"kD column is {[r['kD'] for r in rows]}, not 0.2, 0.6, 1")
for r in rows:
    if abs(float(r["k_visibility"]) + float(r["kD"]) - 1.0) > 1e-12:
        failures.append(f"row kD={r['kD']}: kI = {r['k_visibility']}")
    if int(r["supports"]) <= 0:
        failures.append(f"row kD={r['kD']}: no supports on the shelf")
    # The table line of this row: kD, the supports, then the stable count over the models.
    line = f"{float(r['kD']):5.2f} {int(r['supports']):8d} "
    if not any(l.startswith(line) for l in run.stdout.splitlines()):
        failures.append(f"no table line starting '{line}' in the output")

png = out / "support_weights.png"
data = png.read_bytes()
if data[:8] != b"\x89PNG\r\n\x1a\n":
    failures.append(f"{png} is not a PNG")
else:
    width, height = struct.unpack(">II", data[16:24])
    if (width, height) != (1080, 780):  # 9 x 6.5 inches at 120 dpi
        failures.append(f"{png} is {width} x {height} px, not 1080 x 780")
if any(p.name.endswith(".tmp.png") for p in out.iterdir()):
    failures.append("a temporary figure was left behind")
if "wrote " not in run.stdout:
    failures.append("the notebook did not say what it wrote")

if failures:
    sys.exit("check_support_weights: " + "; ".join(failures))
print("check_support_weights: ok")
