#!/usr/bin/python3
"""A quick look at frames of `tkasim export-vtk` without ParaView: sagittal and coronal
projections of the implant surfaces, clouds, contact-force arrows, ligaments and muscles.

    scripts/plot_vtk_frame.py DIR/CASE.pvd [--frames I,J,...] [-o FRAMES.png]

Reads the .pvd collection and the ASCII .vtp files that tkasim writes (pieces and point data as
in study/export/knee_scene.hpp: surfaces, clouds, contact_forces, ligaments, muscles; ground
frame, mm, N). --frames takes indices into the collection (default: first, middle and last).
One row of two views per frame; force arrows are drawn 10 mm per 1000 N.
Default output: <pvd stem>_frames.png next to the .pvd. Exits 2 with a message for a file that
is not a tkasim export.
"""

import argparse
import os
import sys
import xml.etree.ElementTree as ET

sys.dont_write_bytecode = True  # no __pycache__ in scripts/
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
os.environ.setdefault("MPLBACKEND", "Agg")

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from tkasim_plot import save, setup_style  # noqa: E402
from tkasim_results import TkasimError, run_main  # noqa: E402

PIECES = ["surfaces", "clouds", "contact_forces", "ligaments", "muscles"]
BODY_COLOURS = ["#8a8f98", "#b07d2b", "#4d8f4d", "#1f5fb4"]  # femur, patella, tibia, insert
ARROW_MM_PER_N = 10.0 / 1000.0


def read_collection(path):
    if not os.path.isfile(path):
        raise TkasimError(f"no such file: {path}")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        raise TkasimError(f"{path} is not a ParaView collection (.pvd): {e}")
    if root.tag != "VTKFile" or root.get("type") != "Collection":
        raise TkasimError(f"{path} is not a ParaView collection (.pvd)")
    folder = os.path.dirname(os.path.abspath(path))
    return [(float(d.get("timestep")), os.path.join(folder, d.get("file"))) for d in root.iter("DataSet")]


def numbers(element, dtype=float):
    return np.array((element.text or "").split(), dtype=dtype)


def cells(piece, tag):
    node = piece.find(tag)
    conn = offs = np.zeros(0, dtype=int)
    for a in node.findall("DataArray"):
        if a.get("Name") == "connectivity":
            conn = numbers(a, int)
        elif a.get("Name") == "offsets":
            offs = numbers(a, int)
    starts = np.concatenate([[0], offs[:-1]]) if len(offs) else offs
    return [conn[s:e] for s, e in zip(starts, offs)]


def read_frame(path):
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        raise TkasimError(f"{path} is not a VTK PolyData file: {e}")
    pieces = root.findall("./PolyData/Piece")
    if len(pieces) != len(PIECES):
        raise TkasimError(f"{path} is not a tkasim export ({len(pieces)} pieces, expected {len(PIECES)})")
    out = {}
    for name, piece in zip(PIECES, pieces):
        pts = numbers(piece.find("Points/DataArray")).reshape(-1, 3)
        data = {a.get("Name"): numbers(a).reshape(len(pts), -1) for a in piece.findall("PointData/DataArray")}
        out[name] = {"points": pts, "data": data, "lines": cells(piece, "Lines"),
                     "polys": cells(piece, "Polys")}
    return out


def draw(ax, frame, h, v, title):
    s = frame["surfaces"]
    body = s["data"]["body"][:, 0].astype(int)
    ax.scatter(s["points"][:, h], s["points"][:, v], s=0.3, c=[BODY_COLOURS[b] for b in body], lw=0)
    for line in s["lines"]:
        ax.plot(s["points"][line, h], s["points"][line, v], color="k", lw=0.6)
    c = frame["clouds"]
    body = c["data"]["body"][:, 0].astype(int)
    ax.scatter(c["points"][:, h], c["points"][:, v], s=0.3, c=[BODY_COLOURS[b] for b in body], lw=0, alpha=0.5)
    for name, colour, ls in (("ligaments", "#c0392b", "-"), ("muscles", "#7b3294", "--")):
        p = frame[name]["points"]
        for line in frame[name]["lines"]:
            ax.plot(p[line, h], p[line, v], color=colour, lw=0.8, ls=ls)
    f = frame["contact_forces"]
    vec = f["data"]["force"] * ARROW_MM_PER_N
    on = np.linalg.norm(vec, axis=1) > 0
    ax.quiver(f["points"][on, h], f["points"][on, v], vec[on, h], vec[on, v], angles="xy",
              scale_units="xy", scale=1, color="#ff7f0e", width=0.006, zorder=4)
    both = np.vstack([s["points"], c["points"]])
    lo, hi = both.min(axis=0), both.max(axis=0)
    ax.set_xlim(lo[h] - 20, hi[h] + 20)
    ax.set_ylim(lo[v] - 20, hi[v] + 20)
    ax.set_aspect("equal")
    ax.set_title(title)
    ax.set_xlabel(("x", "y", "z")[h] + " ground (mm)")
    ax.set_ylabel(("x", "y", "z")[v] + " ground (mm)")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("pvd", help="the .pvd that tkasim export-vtk wrote")
    parser.add_argument("--frames", help="indices into the collection, comma separated")
    parser.add_argument("-o", "--output", help="PNG (default: <pvd stem>_frames.png)")
    parser.add_argument("--dpi", type=int, default=120)
    args = parser.parse_args()
    entries = read_collection(args.pvd)
    if not entries:
        raise TkasimError(f"{args.pvd} lists no frames")
    if args.frames:
        try:
            chosen = [int(i) for i in args.frames.split(",")]
        except ValueError:
            raise TkasimError(f"--frames takes indices, not '{args.frames}'")
        bad = [i for i in chosen if not 0 <= i < len(entries)]
        if bad:
            raise TkasimError(f"no frame {bad[0]} (the collection has {len(entries)})")
    else:
        chosen = sorted({0, len(entries) // 2, len(entries) - 1})
    setup_style()
    plt.rcParams["savefig.dpi"] = args.dpi
    fig, axes = plt.subplots(len(chosen), 2, figsize=(10, 4.6 * len(chosen)), squeeze=False,
                             layout="constrained")
    for row, i in zip(axes, chosen):
        t, path = entries[i]
        frame = read_frame(path)
        draw(row[0], frame, 0, 1, f"t = {t:.2f} s: sagittal (x anterior right)")
        draw(row[1], frame, 2, 1, f"t = {t:.2f} s: coronal (z lateral right)")
    fig.suptitle(f"{os.path.basename(args.pvd)}: surfaces and clouds by body, contact forces "
                 f"(orange, 10 mm per 1000 N), ligaments (red), muscles (dashed)", fontsize=10)
    output = args.output or os.path.splitext(args.pvd)[0] + "_frames.png"
    save(fig, output)
    print(f"wrote {output}")
    return 0


if __name__ == "__main__":
    run_main(main)
