#!/usr/bin/python3
"""Tables and figures of the support study (docs/verify.md, "Study") from the CSV files that
build/bin/papercraft-support-study writes (scripts/support-study runs it):

    /usr/bin/python3 scripts/support_study_report.py DIR

Writes DIR/study.md (the tables), DIR/samples_over_d_m.png (per scene and configuration) and
DIR/eq4_against_shell.png (Eq. 4's sag at each sample's support distance against the shell
model's). Deterministic: the same CSV files give the same files.
"""

import csv
import glob
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

CONFIGS = ["paper", "shell", "supported_far_side", "supported_far_side_shell"]
LABEL = {"paper": "paper (fabricate)", "shell": "--physics shell", "supported_far_side": "--fold-rule supported_far_side",
         "supported_far_side_shell": "supported_far_side + shell"}
SCENES = ["stage_set", "media_centre", "jungle"]


def read(pattern):
    rows = []
    for path in sorted(glob.glob(pattern)):
        with open(path, newline="") as f:
            rows.extend(csv.DictReader(f))
    return rows


def f(x):
    return float(x)


def order(rows):
    return sorted(rows, key=lambda r: (SCENES.index(r["scene"]) if r["scene"] in SCENES else 9,
                                       CONFIGS.index(r["config"]) if r["config"] in CONFIGS else 9))


def short(model):
    parts = model.split("+")
    return parts[0] if len(parts) == 1 else "%s+%d" % (parts[0], len(parts) - 1)


def placement_views(views, s):
    per_view = {}
    for v in views:
        if v["scene"] == s["scene"] and v["config"] == s["config"] and v["view"] != "all":
            per_view.setdefault(v["view"], []).append(f(v["visibility"]))
    return ", ".join("%s %.3f" % (k, sum(x) / len(x)) for k, x in per_view.items())


def placement_table(summary, views, models):
    out = ["| scene | placement | supports | verified | samples over d_m | largest sag | lowest buckling factor | "
           "mean I per key view (over models) | time: placement, verification |", "|---|---|---|---|---|---|---|---|---|"]
    for s in order(summary):
        iv = placement_views(views, s)
        failing = [m for m in models if m["scene"] == s["scene"] and m["config"] == s["config"] and m["verdict"] != "verified"]
        why = "; ".join("%s %s" % (short(m["model"]), m["verdict"]) for m in failing)
        verify = "%.1f s" % f(s["verify_seconds"]) if f(s["verify_seconds"]) > 0 else \
            "(in placement: %s verifications)" % s["verifications"]
        note = s.get("note", "")
        if note:  # the placement could not be verified: say why instead of figures
            out.append("| %s, %s | %s | %s | not verified: %s | | | | %s | %.1f s, %s |" % (
                s["scene"], s["scale"], LABEL[s["config"]], s["supports"], note.split(": ", 1)[-1].split(" (")[0],
                placement_views(views, s), f(s["place_seconds"]), verify))
            continue
        out.append("| %s, %s | %s | %s | %s of %s%s | %s | %.2f mm | %s | %s | %.1f s, %s |" % (
            s["scene"], s["scale"], LABEL[s["config"]], s["supports"], s["verified"], s["models"],
            (" (" + why + ")") if why else "", s["samples_over_d_m"], 1000 * f(s["largest_sag_m"]),
            "%.0f" % f(s["lowest_buckling_factor"]) if math.isfinite(f(s["lowest_buckling_factor"])) else "none",
            iv, f(s["place_seconds"]), verify))
    return out


def fold_table(samples, summary):
    """Samples D(m) calls held by a fold alone (Eq. 6 over the supports > 0, the fold term <= 0) and
    how many of them the shell model sags more than d_m, under each rule, on each placement."""
    d_m = {(s["scene"], s["config"]): f(s["d_m_m"]) for s in summary}
    out = ["| scene | placement | samples | held by a fold alone: paper's rule (shell > d_m) | "
           "supported far side (shell > d_m) | D calls held, shell > d_m: paper's rule | supported far side |",
           "|---|---|---|---|---|---|---|"]
    keys = sorted({(r["scene"], r["config"]) for r in samples},
                  key=lambda k: (SCENES.index(k[0]) if k[0] in SCENES else 9, CONFIGS.index(k[1])))
    for scene, config in keys:
        rows = [r for r in samples if r["scene"] == scene and r["config"] == config]
        dm = d_m[(scene, config)]
        cells = []
        for rule in ("d_d_fold_paper", "d_d_fold_supported_far_side"):
            fold_only = [r for r in rows if f(r["d_d_supports"]) > 0 and f(r[rule]) <= 0]
            over = [r for r in fold_only if f(r["sag_m"]) > dm]
            cells.append("%d (%d)" % (len(fold_only), len(over)))
        for rule in ("d_d_fold_paper", "d_d_fold_supported_far_side"):
            held = [r for r in rows if min(f(r["d_d_supports"]), f(r[rule])) <= 0]
            over = [r for r in held if f(r["sag_m"]) > dm]
            cells.append("%d of %d" % (len(over), len(held)))
        out.append("| %s | %s | %d | %s |" % (scene, LABEL[config], len(rows), " | ".join(cells)))
    return out


def eq4_table(samples, summary):
    """Eq. 4 at each sample's distance to its nearest support, where that is within l_m (the
    samples Eq. 6 calls supported by a support), against the shell model's sag there."""
    d_m = {(s["scene"], s["config"]): f(s["d_m_m"]) for s in summary}
    out = ["| scene | placement | samples within l_m of a support | shell sag / Eq. 4 sag: median | "
           "shell > Eq. 4 | shell > d_m | shell > Eq. 4 at the nearest held node's distance |",
           "|---|---|---|---|---|---|---|"]
    keys = sorted({(r["scene"], r["config"]) for r in samples},
                  key=lambda k: (SCENES.index(k[0]) if k[0] in SCENES else 9, CONFIGS.index(k[1])))
    for scene, config in keys:
        rows = [r for r in samples if r["scene"] == scene and r["config"] == config and f(r["d_d_supports"]) <= 0
                and f(r["eq4_sag_m"]) > 1e-9]
        if not rows:
            continue
        ratios = sorted(f(r["sag_m"]) / f(r["eq4_sag_m"]) for r in rows)
        median = ratios[len(ratios) // 2]
        over = sum(f(r["sag_m"]) > f(r["eq4_sag_m"]) for r in rows)
        clamp = [r for r in rows if math.isfinite(f(r["eq4_clamp_sag_m"]))]
        over_clamp = sum(f(r["sag_m"]) > f(r["eq4_clamp_sag_m"]) for r in clamp)
        over_d_m = sum(f(r["sag_m"]) > d_m[(scene, config)] for r in rows)
        out.append("| %s | %s | %d | %.3g | %d (%.0f %%) | %d | %d of %d |" % (
            scene, LABEL[config], len(rows), median + 0.0, over, 100.0 * over / len(rows), over_d_m, over_clamp,
            len(clamp)))
    return out


def figure_samples(summary, path):
    fig, ax = plt.subplots(figsize=(8, 4))
    scenes = [s for s in SCENES if any(r["scene"] == s for r in summary)]
    width = 0.2
    for k, config in enumerate(CONFIGS):
        xs, ys = [], []
        for i, scene in enumerate(scenes):
            r = [x for x in summary if x["scene"] == scene and x["config"] == config]
            x = i + (k - 1.5) * width
            if not r or r[0].get("note"):  # not run, or not verifiable: no bar, a word
                ax.text(x, 0.3, "not run" if not r else "not verified", rotation=90, fontsize=7, ha="center")
                continue
            xs.append(x)
            ys.append(int(r[0]["samples_over_d_m"]))
            if ys[-1] == 0:
                ax.text(x, 0.3, "0", fontsize=7, ha="center")
        ax.bar(xs, ys, width, label=LABEL[config], color="C%d" % k)
    ax.set_xlim(-0.6, len(scenes) - 0.4)
    ax.set_xticks(range(len(scenes)))
    ax.set_xticklabels(scenes)
    ax.set_ylabel("samples the shell model sags more than d_m")
    ax.set_yscale("symlog", linthresh=10)
    ax.legend(fontsize=8)
    ax.set_title("Placements verified as built (shell model, self-weight)")
    fig.tight_layout()
    fig.savefig(path, dpi=110, metadata={"Software": None})
    plt.close(fig)


def figure_eq4(samples, summary, path):
    d_m = {(s["scene"], s["config"]): f(s["d_m_m"]) for s in summary}
    fig, axes = plt.subplots(1, 3, figsize=(12, 4), sharey=True)
    for ax, scene in zip(axes, SCENES):
        rows = [r for r in samples if r["scene"] == scene and r["config"] == "paper" and
                math.isfinite(f(r["support_distance_m"])) and f(r["l_m"]) > 0]
        if not rows:
            continue
        dm = d_m[(scene, "paper")]
        x = [f(r["support_distance_m"]) / f(r["l_m"]) for r in rows]
        y = [max(f(r["sag_m"]), 1e-7) / dm for r in rows]
        ax.scatter(x, y, s=3, alpha=0.4, label="shell model at the §5.3 samples")
        xs = [0.02 * i for i in range(1, 501)]
        ax.plot(xs, [t ** 4 for t in xs], "k-", label="Eq. 4, horizontal: (l / l_m)^4")
        ax.axhline(1.0, color="r", lw=0.8, ls="--", label="d_m")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(0.02, 10)
        ax.set_ylim(1e-4, 1e3)
        ax.set_title(scene + " (paper's placement)")
        ax.set_xlabel("distance to the nearest support / l_m")
    axes[0].set_ylabel("sag / d_m")
    axes[0].legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110, metadata={"Software": None})
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    d = sys.argv[1]
    summary = read(os.path.join(d, "*_summary.csv"))
    if not summary:
        print("support_study_report: no *_summary.csv in " + d, file=sys.stderr)
        return 2
    models = read(os.path.join(d, "*_models.csv"))
    views = read(os.path.join(d, "*_views.csv"))
    samples = read(os.path.join(d, "*_samples.csv"))
    lines = ["# Support study: tables (scripts/support_study_report.py)", "", "## Placements", ""]
    lines += placement_table(summary, views, models)
    lines += ["", "## Folds as line supports", ""] + fold_table(samples, summary)
    lines += ["", "## Eq. 4 at the sample spacing", ""] + eq4_table(samples, summary)
    lines += ["", "## Isotropy", "", "| scene | orthotropic l_m (MD / CD) | samples over d_m |", "|---|---|---|",
              "| (to come with the orthotropic model) | | |", ""]
    with open(os.path.join(d, "study.md"), "w") as out:
        out.write("\n".join(lines))
    figure_samples(summary, os.path.join(d, "samples_over_d_m.png"))
    figure_eq4(samples, summary, os.path.join(d, "eq4_against_shell.png"))
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
