#!/usr/bin/python3
"""Picture of a design before it runs: insert surfaces with their hulls, condyle and patella
clouds, cams and posts, ligaments and muscle lines, at the run's initial pose.

    scripts/plot_design.py [MODEL.toml | DESIGN.json] [-o DESIGN.png] [--tkasim PATH]
                           [--json-out FILE]

Without an argument, the built-in default design. A model file is handed to
`tkasim geometry design` (study/export/design_picture.hpp documents its JSON: every surface
sampled over its hull, every cloud, in the tibial-component frame T, mm); a .json file written
by that command is read directly. The tkasim binary is --tkasim, else $TKASIM, else
build/study/tkasim of this repository, else `tkasim` on PATH.

Panels:
  - top view of the insert (looking down -y, anterior up, lateral right for a right knee): the
    plateau and post surfaces shaded by height, their hulls, and the footprints of the clouds
    that touch them (points within 1.5 mm of the surface at the start), cams included;
  - sagittal view (medial side seen from lateral: anterior right, superior up) and coronal view
    (seen from anterior: lateral right), every surface and cloud by body, ligament bundles and
    muscle lines.
Default output: results/<name>_design.png. Exits 2 with a message for a missing or unreadable
file or a model tkasim rejects.
"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

sys.dont_write_bytecode = True  # no __pycache__ in scripts/
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
os.environ.setdefault("MPLBACKEND", "Agg")

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from tkasim_plot import save, setup_style  # noqa: E402
from tkasim_results import TkasimError, run_main  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BODY_COLOURS = {"femur": "#8a8f98", "patella": "#b07d2b", "insert": "#1f5fb4", "tibia": "#4d8f4d"}
LIGAMENT_COLOUR = "#c0392b"
MUSCLE_COLOUR = "#7b3294"
FOOTPRINT_MM = 1.5  # cloud points within this distance of the surface count as its footprint


def find_tkasim(given):
    for candidate in (given, os.environ.get("TKASIM"), os.path.join(REPO, "build", "study", "tkasim")):
        if candidate and os.path.isfile(candidate) and os.access(candidate, os.X_OK):
            return candidate
    found = shutil.which("tkasim")
    if found:
        return found
    raise TkasimError("no tkasim binary: build it (scripts/build) or give --tkasim PATH")


def load_design(source, tkasim, json_out):
    """The design JSON: read it, or let `tkasim geometry design` write it."""
    if source and source.endswith(".json"):
        if not os.path.isfile(source):
            raise TkasimError(f"no such file: {source}")
        path = source
    else:
        if source and not os.path.isfile(source):
            raise TkasimError(f"no such file: {source}")
        path = json_out or os.path.join(tempfile.mkdtemp(prefix="tkasim_design_"), "design.json")
        cmd = [find_tkasim(tkasim), "geometry", "design"] + ([source] if source else []) + ["-o", path]
        done = subprocess.run(cmd, capture_output=True, text=True)
        if done.returncode != 0:
            raise TkasimError(f"tkasim geometry design failed: {done.stderr.strip() or done.stdout.strip()}")
    try:
        with open(path) as f:
            design = json.load(f)
    except (OSError, ValueError) as e:
        raise TkasimError(f"{path} is not a tkasim design file: {e}")
    if design.get("format") != "tkasim-design":
        raise TkasimError(f"{path} is not a tkasim design file (no format 'tkasim-design')")
    for item in design["surfaces"] + design["clouds"]:
        item["points"] = np.asarray(item["points"], dtype=float).reshape(-1, 3)
    for s in design["surfaces"]:
        s["triangles"] = np.asarray(s["triangles"], dtype=int).reshape(-1, 3)
        s["hull"] = np.asarray(s["hull"], dtype=float).reshape(-1, 3)
    return design


def closed(a):
    return np.vstack([a, a[:1]]) if len(a) else a


def distance_to_surface(surface, q):
    """Distance of points q (n x 3) to the nearest vertex of a surface's mesh [mm]."""
    p = surface["points"]
    best = np.full(len(q), np.inf)
    for start in range(0, len(q), 512):
        d = np.linalg.norm(q[start:start + 512, None, :] - p[None, :, :], axis=2)
        best[start:start + 512] = d.min(axis=1)
    return best


def faces_up(surface):
    """True when the surface's mesh mostly faces +y (a plateau, not a post wall)."""
    p, t = surface["points"], surface["triangles"]
    if len(t) == 0:
        return False
    n = np.cross(p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]])
    total = n.sum(axis=0)
    return abs(total[1]) > 0.7 * np.linalg.norm(total)


def draw_top(ax, design, fig):
    """The insert from above: z (lateral) right, x (anterior) up."""
    insert = [s for s in design["surfaces"] if s["body"] in ("insert", "tibia")]
    pairs = {p["surface"]: p["cloud"] for p in design["pairs"]}
    clouds = {c["name"]: c for c in design["clouds"]}
    up = [s for s in insert if faces_up(s)]
    ys = np.concatenate([s["points"][:, 1] for s in up]) if up else np.zeros(1)
    norm = matplotlib.colors.Normalize(np.min(ys), np.max(ys))
    mappable = None
    for s in insert:
        p = s["points"]
        if s in up:
            mappable = ax.tripcolor(p[:, 2], p[:, 0], s["triangles"], p[:, 1], shading="gouraud",
                                    cmap="viridis", norm=norm)
            h = closed(s["hull"])
            ax.plot(h[:, 2], h[:, 0], color="k", lw=1.0)
        else:  # a post wall, seen from above: its sampled points and its hull edge
            ax.scatter(p[:, 2], p[:, 0], s=1.5, color="#555555", lw=0)
            h = closed(s["hull"])
            ax.plot(h[:, 2], h[:, 0], color="#555555", lw=0.8)
        c = p.mean(axis=0)
        ax.annotate(s["name"].split(".", 1)[-1].replace("_", " "), (c[2], c[0]), fontsize=7,
                    ha="center", va="center", color="white" if s in up else "k", weight="bold")
        cloud = clouds.get(pairs.get(s["name"], ""))
        if cloud is None:
            continue
        q = cloud["points"]
        near = distance_to_surface(s, q) < FOOTPRINT_MM
        ax.scatter(q[near, 2], q[near, 0], s=3, color="#ff7f0e", lw=0, zorder=3)
    ax.scatter([], [], s=10, color="#ff7f0e", label=f"cloud points within {FOOTPRINT_MM:g} mm")
    ax.plot([], [], color="k", lw=1.0, label="hull")
    if mappable is not None:
        fig.colorbar(mappable, ax=ax, shrink=0.7, pad=0.02, label="plateau height y (mm)")
    ax.set_aspect("equal")
    ax.set_xlabel("z lateral (mm)")
    ax.set_ylabel("x anterior (mm)")
    ax.set_title("Insert, top view, with cloud footprints")
    ax.legend(loc="lower right", fontsize=7)


def draw_side(ax, design, h, v, h_label, v_label, title):
    """Projection onto axes (h, v) of T: surfaces and clouds by body, ligaments, muscles."""
    for s in design["surfaces"]:
        p = s["points"]
        ax.scatter(p[:, h], p[:, v], s=0.6, color=BODY_COLOURS.get(s["body"], "k"), lw=0)
        hull = closed(s["hull"])
        ax.plot(hull[:, h], hull[:, v], color=BODY_COLOURS.get(s["body"], "k"), lw=0.8)
    for c in design["clouds"]:
        p = c["points"]
        ax.scatter(p[:, h], p[:, v], s=0.6, color=BODY_COLOURS.get(c["body"], "k"), lw=0, alpha=0.6)
    for lig in design["ligaments"]:
        o, i = lig["origin"], lig["insertion"]
        ax.plot([o[h], i[h]], [o[v], i[v]], color=LIGAMENT_COLOUR, lw=0.9, alpha=0.8)
    for m in design["muscles"]:
        o, i = m["origin"], m["insertion"]
        ax.plot([o[h], i[h]], [o[v], i[v]], color=MUSCLE_COLOUR, lw=0.9, ls="--", alpha=0.8)
    for body, colour in BODY_COLOURS.items():
        ax.scatter([], [], s=10, color=colour, label=body)
    ax.plot([], [], color=LIGAMENT_COLOUR, label="ligament bundles")
    ax.plot([], [], color=MUSCLE_COLOUR, ls="--", label="muscle lines")
    # the implant region, not the far ends of the muscle lines
    pts = np.vstack([s["points"] for s in design["surfaces"]] + [c["points"] for c in design["clouds"]])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = 15.0
    ax.set_xlim(lo[h] - pad, hi[h] + pad)
    ax.set_ylim(lo[v] - pad, hi[v] + pad)
    ax.set_aspect("equal")
    ax.set_xlabel(h_label)
    ax.set_ylabel(v_label)
    ax.set_title(title)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("design", nargs="?", help="model file (TOML) or design JSON (default: built-in)")
    parser.add_argument("-o", "--output", help="PNG (default: results/<name>_design.png)")
    parser.add_argument("--tkasim", help="tkasim binary")
    parser.add_argument("--json-out", help="keep the design JSON that tkasim writes here")
    parser.add_argument("--dpi", type=int, default=150, help="resolution of the PNG")
    args = parser.parse_args()
    design = load_design(args.design, args.tkasim, args.json_out)
    setup_style()
    plt.rcParams["savefig.dpi"] = args.dpi
    fig = plt.figure(figsize=(15, 4.8), layout="constrained")
    grid = fig.add_gridspec(1, 3, width_ratios=[1.1, 1, 1])
    draw_top(fig.add_subplot(grid[0]), design, fig)
    side = fig.add_subplot(grid[1])
    draw_side(side, design, 0, 1, "x anterior (mm)", "y superior (mm)", "Sagittal view (from lateral)")
    side.legend(loc="upper left", fontsize=7, markerscale=1.5)
    draw_side(fig.add_subplot(grid[2]), design, 2, 1, "z lateral (mm)", "y superior (mm)",
              "Coronal view (from anterior)")
    n_points = sum(len(c["points"]) for c in design["clouds"])
    fig.suptitle(f"Design '{design['name']}' at its initial pose ({design['start_flexion_deg']:.0f} deg "
                 f"flexion): {len(design['surfaces'])} surfaces, {len(design['clouds'])} clouds "
                 f"({n_points} points), {len(design['pairs'])} contact pairs, tibial frame T",
                 fontsize=11, weight="bold")
    output = args.output or os.path.join("results", f"{design['name']}_design.png")
    save(fig, output)
    print(f"{design['name']}: design picture written to {output}")
    return 0


if __name__ == "__main__":
    run_main(main)
