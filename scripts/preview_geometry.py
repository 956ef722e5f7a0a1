#!/usr/bin/python3
"""Preview of a model's imported contact geometry: fit residuals, hulls and clouds, as a PNG.

    scripts/preview_geometry.py MODEL.toml [--residuals FITS.csv] [-o PREVIEW.png]

Reads the [geometry.surfaces."NAME"] and [geometry.clouds."NAME"] sections that
`tkasim geometry` writes (engine/model/geometry_imports.hpp) and draws, per surface:
  - its height map h(u, v) over the convex hull (mm, in the surface frame), the hull, and the
    cloud points of the contact pairs that use the surface, projected into the surface frame at
    the neutral pose (every body frame at the same place: the femoral frame F on the tibial
    frame T, as at 0 deg of flexion). Points within 1 mm of the surface are black, the others
    grey; clouds on the patella have no neutral pose and are not projected;
  - with --residuals (the CSV of `tkasim geometry surface --residuals`), the residual
    h(u, v) - h_vertex of every fitted vertex in um, with its RMS and maximum;
and per cloud its points in the body frame, seen along the body axis in which the cloud is
thinnest (a condyle from the side, a dome from the front), with count and total area. Contact pairs come from the model's [contact.NAME] tables, else the usual names
(femur.medial_condyle on insert.medial_plateau, ...).

Exits 1 with a message for a missing or unreadable file, a model without [geometry] sections or
a residuals file without the expected columns.
"""

import argparse
import csv
import math
import os
import re
import sys
import tomllib

os.environ.setdefault("MPLBACKEND", "Agg")

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.path import Path  # noqa: E402

DEFAULT_PAIRS = {
    "medial_tf": ("femur.medial_condyle", "insert.medial_plateau"),
    "lateral_tf": ("femur.lateral_condyle", "insert.lateral_plateau"),
    "patellofemoral": ("patella.dome", "femur.trochlea"),
    "posterior_cam": ("femur.posterior_cam", "insert.posterior_post"),
    "anterior_cam": ("femur.anterior_cam", "insert.anterior_post"),
}


def fail(message):
    print(f"preview_geometry: error: {message}", file=sys.stderr)
    sys.exit(1)


def rot_body_xyz(deg):
    """R = Rx(a) Ry(b) Rz(c) for body-fixed X-Y-Z angles in degrees."""
    a, b, c = (math.radians(x) for x in deg)
    rx = np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])
    ry = np.array([[math.cos(b), 0, math.sin(b)], [0, 1, 0], [-math.sin(b), 0, math.cos(b)]])
    rz = np.array([[math.cos(c), -math.sin(c), 0], [math.sin(c), math.cos(c), 0], [0, 0, 1]])
    return rx @ ry @ rz


class Surface:
    """h(u, v) = sum c_ij s^i t^j, s = (u - u0) / su, t = (v - v0) / sv (BivariatePolynomial)."""

    def __init__(self, name, table):
        self.name = name
        try:
            self.body = table.get("body", "insert")
            self.origin = np.array(table.get("origin_mm", [0, 0, 0]), dtype=float)
            self.R = rot_body_xyz(table.get("rotation_deg", [0, 0, 0]))
            self.degree = int(table["degree"])
            self.centre = np.array(table.get("centre_mm", [0, 0]), dtype=float)
            self.scale = np.array(table.get("scale_mm", [1, 1]), dtype=float)
            self.coef = np.array(table["coefficients_mm"], dtype=float)
            self.hull = np.array(table["hull_mm"], dtype=float)
            self.source = table.get("source", "")
        except (KeyError, TypeError, ValueError) as e:
            fail(f"surface '{name}': missing or malformed key {e}")
        n = self.degree
        if len(self.coef) != (n + 1) * (n + 2) // 2:
            fail(f"surface '{name}': {len(self.coef)} coefficients for degree {n}")
        self.powers = [(i, j) for i in range(n + 1) for j in range(n + 1 - i)]

    def height(self, u, v):
        s = (u - self.centre[0]) / self.scale[0]
        t = (v - self.centre[1]) / self.scale[1]
        h = np.zeros_like(s, dtype=float)
        for c, (i, j) in zip(self.coef, self.powers):
            h += c * s**i * t**j
        return h

    def to_surface(self, p_body):
        """Points (N, 3) in the body frame -> (u, height, v) in the surface frame."""
        return (p_body - self.origin) @ self.R


def read_model(path):
    try:
        with open(path, "rb") as f:
            model = tomllib.load(f)
    except FileNotFoundError:
        fail(f"{path}: no such file")
    except (OSError, tomllib.TOMLDecodeError) as e:
        fail(f"{path}: cannot read the model: {e}")
    g = model.get("geometry", {})
    surfaces = {k: Surface(k, v) for k, v in g.get("surfaces", {}).items()}
    clouds = {}
    for name, c in g.get("clouds", {}).items():
        pts = np.array(c.get("points_mm", []), dtype=float).reshape(-1, 3)
        areas = np.array(c.get("areas_mm2", []), dtype=float)
        if len(pts) == 0 or len(areas) != len(pts):
            fail(f"cloud '{name}': points_mm and areas_mm2 must be non-empty and of equal length")
        clouds[name] = {"body": c.get("body", "femur"), "points": pts, "areas": areas}
    if not surfaces and not clouds:
        fail(f"{path}: no [geometry.surfaces] or [geometry.clouds] sections")
    pairs = {k: (v[0], v[1]) for k, v in DEFAULT_PAIRS.items()}
    for name, p in model.get("contact", {}).items():
        if isinstance(p, dict):
            cloud, surface = p.get("cloud", pairs.get(name, ("", ""))[0]), p.get(
                "surface", pairs.get(name, ("", ""))[1])
            if p.get("enabled", True):
                pairs[name] = (cloud, surface)
            else:
                pairs.pop(name, None)
    return model, surfaces, clouds, pairs


def read_residuals(path):
    rows = {}
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            need = {"surface", "u_mm", "v_mm", "residual_um"}
            if not reader.fieldnames or not need <= set(reader.fieldnames):
                fail(f"{path}: expected the columns {', '.join(sorted(need))} "
                     "(tkasim geometry surface --residuals)")
            for r in reader:
                rows.setdefault(r["surface"], []).append(
                    (float(r["u_mm"]), float(r["v_mm"]), float(r["residual_um"])))
    except FileNotFoundError:
        fail(f"{path}: no such file")
    except (OSError, ValueError) as e:
        fail(f"{path}: cannot read the residuals: {e}")
    return {k: np.array(v) for k, v in rows.items()}


def closed(poly):
    return np.vstack([poly, poly[:1]])


def draw_surface(ax, s, clouds, pairs, fig):
    hull = s.hull
    lo, hi = hull.min(axis=0), hull.max(axis=0)
    pad = 0.03 * (hi - lo)
    u = np.linspace(lo[0], hi[0], 220)
    v = np.linspace(lo[1], hi[1], 220)
    U, V = np.meshgrid(u, v)
    H = s.height(U, V)
    inside = Path(closed(hull)).contains_points(np.c_[U.ravel(), V.ravel()], radius=1e-9)
    H = np.where(inside.reshape(U.shape), H, np.nan)
    cf = ax.contourf(V, U, H, levels=24, cmap="viridis")
    ax.contour(V, U, H, levels=12, colors="white", linewidths=0.3, alpha=0.6)
    fig.colorbar(cf, ax=ax, shrink=0.85, label="height h [mm]")
    ax.plot(closed(hull)[:, 1], closed(hull)[:, 0], "k-", lw=1.2, label="convex hull")
    projected = 0
    for cloud_name, surface_name in pairs.values():
        if surface_name != s.name or cloud_name not in clouds:
            continue
        c = clouds[cloud_name]
        if c["body"] == "patella":
            continue
        p = s.to_surface(c["points"])
        gap = p[:, 1] - s.height(p[:, 0], p[:, 2])
        near = np.abs(gap) < 1.0
        ax.scatter(p[~near, 2], p[~near, 0], s=1.5, c="0.6", lw=0)
        ax.scatter(p[near, 2], p[near, 0], s=3, c="k", lw=0,
                   label=f"{cloud_name} within 1 mm ({near.sum()})")
        projected += 1
    ax.set_xlim(lo[1] - pad[1], hi[1] + pad[1])
    ax.set_ylim(lo[0] - pad[0], hi[0] + pad[0])
    ax.set_aspect("equal")
    ax.set_xlabel("v [mm]")
    ax.set_ylabel("u [mm]")
    fit = re.search(r"RMS ([0-9.]+) um, max ([0-9.]+) um", s.source)
    fit_text = f", RMS {fit.group(1)} um, max {fit.group(2)} um" if fit else ""
    ax.set_title(f"{s.name} ({s.body}): degree {s.degree}{fit_text}", fontsize=9)
    if projected:
        ax.legend(loc="lower left", fontsize=7, framealpha=0.8)


def draw_residuals(ax, s, r, fig):
    lim = max(1e-9, np.percentile(np.abs(r[:, 2]), 99.5))
    sc = ax.scatter(r[:, 1], r[:, 0], c=r[:, 2], s=2, cmap="coolwarm", vmin=-lim, vmax=lim, lw=0)
    fig.colorbar(sc, ax=ax, shrink=0.85, label="residual h(u, v) - h_vertex [um]")
    ax.plot(closed(s.hull)[:, 1], closed(s.hull)[:, 0], "k-", lw=0.8)
    rms = math.sqrt(float(np.mean(r[:, 2] ** 2)))
    worst = np.argmax(np.abs(r[:, 2]))
    ax.plot(r[worst, 1], r[worst, 0], "o", mfc="none", mec="k", ms=8)
    ax.set_aspect("equal")
    ax.set_xlabel("v [mm]")
    ax.set_ylabel("u [mm]")
    ax.set_title(f"{s.name} residuals: {len(r)} vertices, RMS {rms:.1f} um, "
                 f"max {abs(r[worst, 2]):.1f} um (circled)", fontsize=9)


def draw_cloud(ax, name, c, fig):
    """The cloud seen along its thinnest body axis (a condyle from the side, the dome from the front)."""
    p, a = c["points"], c["areas"]
    labels = ["x anterior", "y superior", "z lateral"]
    thin = int(np.argmin(np.ptp(p, axis=0)))
    i, j = [k for k in range(3) if k != thin]
    sc = ax.scatter(p[:, i], p[:, j], c=p[:, thin], s=3, cmap="plasma", lw=0)
    fig.colorbar(sc, ax=ax, shrink=0.85, label=f"{labels[thin]} [mm]")
    ax.set_aspect("equal")
    ax.set_xlabel(f"{labels[i]} [mm]")
    ax.set_ylabel(f"{labels[j]} [mm]")
    ax.set_title(f"{name} ({c['body']}): {len(p)} points, {a.sum():.0f} mm^2, "
                 f"mean {a.mean():.2f} mm^2/point", fontsize=9)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("model", help="model TOML with [geometry] sections")
    ap.add_argument("--residuals", help="CSV from tkasim geometry surface --residuals")
    ap.add_argument("-o", "--output", help="PNG to write (default: MODEL stem + _geometry.png)")
    args = ap.parse_args()
    _, surfaces, clouds, pairs = read_model(args.model)
    residuals = read_residuals(args.residuals) if args.residuals else {}
    panels = []
    for name, s in surfaces.items():
        panels.append(("surface", name))
        if name in residuals:
            panels.append(("residuals", name))
    panels += [("cloud", name) for name in clouds]
    cols = 2 if residuals else 3
    rows = math.ceil(len(panels) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(6.2 * cols, 5.2 * rows), squeeze=False)
    for ax, (kind, name) in zip(axes.ravel(), panels):
        if kind == "surface":
            draw_surface(ax, surfaces[name], clouds, pairs, fig)
        elif kind == "residuals":
            draw_residuals(ax, surfaces[name], residuals[name], fig)
        else:
            draw_cloud(ax, name, clouds[name], fig)
    for ax in axes.ravel()[len(panels):]:
        ax.axis("off")
    fig.suptitle(f"{os.path.basename(args.model)}: imported geometry (surface frames: u along the "
                 "vertical axis, v across)", fontsize=11)
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.35 / (5.2 * rows)))
    out = args.output or os.path.splitext(args.model)[0] + "_geometry.png"
    try:
        fig.savefig(out, dpi=110)
    except OSError as e:
        fail(f"{out}: cannot write the PNG: {e}")
    print(out)


if __name__ == "__main__":
    main()
