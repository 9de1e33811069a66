"""Q-criterion isosurfaces in the manner of the paper's figures 5 and 9.

Reads a fields/fields_<step>.h5 file, extracts the isosurface Q = LEVEL (U_ref/L)^2 (paper
eq. 13 convention, Q = -du_i/dx_j du_j/dx_i, so the paper's LEVEL is 15) with
skimage.measure.marching_cubes on the fine level and on the coarse level outside the fine
block, and renders it in grey with the wing and rod points in red drawn over it (matplotlib
Poly3DCollection, headless). Prints the Q range and the number of triangles per level. By
default only a cube of half-side 2L around the model is read and drawn (--whole for the entire
domain). Without --level the paper's 15 is used where it gives a surface (at least
--min-triangles); at a reduced resolution, where Q barely reaches 15 (U_ref/L)^2, a level of a
third of the largest Q drawn is chosen instead and the title says so. An empty surface is an error (exit status 1).

    /usr/bin/python3 -m postprocess.qcriterion OUT/fields/fields_60000.h5 -o q.png
        [--level 15] [--view top|side|persp] [--half-width 2 | --whole]
"""

import argparse
import sys

import numpy as np
from skimage.measure import marching_cubes

from .fields import LEVELS, coarsest_level, domain_centre, level_extent, load_fields
from .inputs import HelpFormatter, require_h5, run

PAPER_LEVEL = 15.0  # (U_ref/L)^2, figures 5 and 9

VIEWS = {"persp": (28.0, -60.0), "top": (89.0, -90.0), "side": (0.0, -90.0)}  # elev, azim


def q_unit(attrs):
    """(U_ref/L)^2 in fine-lattice units, the unit of the paper's isosurface levels."""
    return (attrs["U_ref"] / attrs["L_cells"]) ** 2


def q_from_velocity(u, spacing):
    """Q of eq. (13), -du_i/dx_j du_j/dx_i, from u (nz, ny, nx, 3) with node spacing `spacing`
    (x, y, z) by second-order differences (numpy.gradient): a check of the solver's Q."""
    u = np.asarray(u, dtype=np.float64)
    h = np.asarray(spacing, dtype=np.float64).reshape(-1)
    if h.size == 1:
        h = np.repeat(h, 3)
    # grad[i][j] = du_i/dx_j; array axes are z, y, x
    grad = [[np.gradient(u[..., i], h[j], axis=2 - j, edge_order=2) for j in range(3)]
            for i in range(3)]
    return -sum(grad[i][j] * grad[j][i] for i in range(3) for j in range(3))


def level_surface(level, q_iso, step_size=1):
    """Isosurface Q = q_iso of one level: (vertices (M, 3) x y z in fine cells, faces (K, 3)).
    Empty arrays when Q does not reach q_iso on the level."""
    q = np.asarray(level["Q"], dtype=np.float32)
    empty = (np.zeros((0, 3)), np.zeros((0, 3), dtype=int))
    if min(q.shape) < 2 or not (np.nanmin(q) < q_iso < np.nanmax(q)):
        return empty
    h = level["spacing"]
    verts, faces, _, _ = marching_cubes(q, q_iso, spacing=(h[2], h[1], h[0]),
                                        step_size=step_size, allow_degenerate=False)
    return verts[:, ::-1] + level["origin"], faces


def _keep_faces(verts, faces, keep):
    """The faces (with their vertices renumbered) whose centroids satisfy keep(centroids)."""
    if not len(faces):
        return verts[:0], faces
    sel = keep(verts[faces].mean(axis=1))
    faces = faces[sel]
    used, inverse = np.unique(faces.reshape(-1), return_inverse=True)
    return verts[used], inverse.reshape(-1, 3)


def _inside(points, lo, hi):
    return np.all((points >= lo) & (points <= hi), axis=1)


def q_surfaces(data, level=15.0, step_size=1, box=None):
    """Isosurfaces Q = level (U_ref/L)^2 per level of `data` (from load_fields), as
    {name: (vertices, faces)}: the fine level's, and the coarse level's with the triangles
    inside the fine block removed. `box` = (lo, hi) keeps only triangles whose centroids lie
    inside it."""
    q_iso = level * q_unit(data["attrs"])
    fine = data["levels"].get("fine")
    out = {}
    for name in LEVELS:
        lev = data["levels"].get(name)
        if lev is None or "Q" not in lev:
            continue
        verts, faces = level_surface(lev, q_iso, step_size)
        if name != "fine" and fine is not None:
            flo, fhi = level_extent(fine)
            verts, faces = _keep_faces(verts, faces, lambda c: ~_inside(c, flo, fhi))
        if box is not None:
            verts, faces = _keep_faces(verts, faces, lambda c: _inside(c, box[0], box[1]))
        out[name] = (verts, faces)
    return out


def peak_q(data):
    """The largest Q of the levels of `data`, in (U_ref/L)^2."""
    unit = q_unit(data["attrs"])
    peak = 0.0
    for name in LEVELS:
        lev = data["levels"].get(name)
        if lev is not None and "Q" in lev and lev["Q"].size:
            peak = max(peak, float(np.nanmax(lev["Q"])) / unit)
    return peak


def choose_level(data, box=None, min_triangles=1000, paper=PAPER_LEVEL):
    """(level, automatic): the paper's level where its isosurface inside `box` has at least
    `min_triangles`, else a third of the largest Q (two significant digits), in (U_ref/L)^2."""
    surfaces = q_surfaces(data, paper, 1, box)
    peak = peak_q(data)
    if sum(len(f) for _, f in surfaces.values()) >= min_triangles or peak <= 0:
        return paper, False
    return float(f"{peak / 3:.2g}"), True


def model_centre(data):
    """The body centre: the fine block's centre (the block is centred on the body), else the
    mean of the Lagrangian points, else the domain centre."""
    fine = data["levels"].get("fine")
    if fine is not None:
        lo, hi = level_extent(fine)
        return 0.5 * (lo + hi)
    if data["points"] is not None and len(data["points"]):
        return data["points"].mean(axis=0)
    return domain_centre(data)


def _shaded_grey(tris):
    """Two-sided Lambert shading of triangles (K, 3, 3) in plot coordinates."""
    n = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-30)
    light = np.array([0.4, -0.5, 0.77])
    light /= np.linalg.norm(light)
    g = 0.42 + 0.5 * np.abs(n @ light)
    return np.column_stack([g, g, g, np.ones_like(g)])


def render(data, surfaces, out, view="persp", box=None, title=None):
    """Draws `surfaces` (from q_surfaces) and the Lagrangian points of `data` and saves the
    figure to `out`. World x, y, z are drawn with y (up) vertical. Returns the paths written."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    from .figure_output import plt, save_figure

    length = data["attrs"]["L_cells"]
    fig = plt.figure(figsize=(7.0, 6.2))
    ax = fig.add_subplot(projection="3d")
    to_plot = [0, 2, 1]  # plot axes (X, Y, Z) = world (x, z, y): y is drawn vertical
    lows, highs = [], []
    for verts, faces in surfaces.values():
        if not len(faces):
            continue
        tris = verts[faces][:, :, to_plot] / length
        ax.add_collection3d(Poly3DCollection(tris, facecolors=_shaded_grey(tris),
                                             edgecolors="none", linewidths=0, zorder=1))
        lows.append(verts.min(axis=0))
        highs.append(verts.max(axis=0))
    pts = data["points"]
    if pts is not None and len(pts):
        p = pts[:, to_plot] / length
        # Drawn last, over the surface: mplot3d's depth sort would hide most wing points.
        ax.computed_zorder = False
        ax.scatter(p[:, 0], p[:, 1], p[:, 2], s=0.8, c="red", depthshade=False, zorder=2)
        lows.append(pts.min(axis=0))
        highs.append(pts.max(axis=0))
    if box is not None:
        lo, hi = np.asarray(box[0], float), np.asarray(box[1], float)
    elif lows:
        lo, hi = np.min(lows, axis=0), np.max(highs, axis=0)
    else:
        lo, hi = level_extent(coarsest_level(data))
    # a cube of equal scales on all axes around what is drawn
    mid = 0.5 * (lo + hi)[to_plot] / length
    half = max(0.5 * np.max(hi - lo) / length, 1e-6)
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] + half, mid[1] - half)  # z decreasing: right-handed despite x, z, y
    ax.set_zlim(mid[2] - half, mid[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("$x/L$")
    ax.set_ylabel("$z/L$")
    ax.set_zlabel("$y/L$")
    elev, azim = VIEWS[view]
    ax.view_init(elev=elev, azim=azim)
    if view == "top":  # the vertical axis points at the viewer
        ax.set_zticks([])
        ax.set_zlabel("")
    if title:
        ax.set_title(title, fontsize=10)
    fig.tight_layout()
    return save_figure(fig, out)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=HelpFormatter)
    parser.add_argument("fields", help="fields_<step>.h5 written by winglbm run")
    parser.add_argument("-o", "--output", required=True, help="PNG (or PDF) to write")
    parser.add_argument("--level", type=float,
                        help="isosurface level in (U_ref/L)^2 (default: the paper's 15 where it "
                             "gives --min-triangles, else a third of the largest Q drawn)")
    parser.add_argument("--min-triangles", type=int, default=1000,
                        help="the fewest triangles for which the paper's level is kept")
    parser.add_argument("--view", choices=sorted(VIEWS), default="persp",
                        help="persp (figure 5), top (figure 9: from above), side")
    region = parser.add_mutually_exclusive_group()
    region.add_argument("--half-width", type=float, default=2.0,
                        help="read and draw a cube of this half-side (in L) around the model")
    region.add_argument("--whole", action="store_true", help="the whole domain")
    parser.add_argument("--max-triangles", type=int, default=300000,
                        help="coarsen the marching cubes (step_size) until the drawn surface "
                             "has at most this many triangles")
    args = parser.parse_args(argv)
    require_h5(args.fields, "field file (fields_<step>.h5)", any_of=LEVELS)

    box = None
    if not args.whole:
        meta = load_fields(args.fields, names=())
        centre, length = model_centre(meta), meta["attrs"]["L_cells"]
        dom_lo, dom_hi = level_extent(coarsest_level(meta))
        box = (np.maximum(centre - args.half_width * length, dom_lo),
               np.minimum(centre + args.half_width * length, dom_hi))
    data = load_fields(args.fields, names=("Q",), box=box)
    unit = q_unit(data["attrs"])
    for name in LEVELS:
        lev = data["levels"].get(name)
        if lev is not None and "Q" in lev:
            q = lev["Q"]
            print(f"Q range {name}: [{np.nanmin(q):.6g}, {np.nanmax(q):.6g}] lattice = "
                  f"[{np.nanmin(q) / unit:.6g}, {np.nanmax(q) / unit:.6g}] (U_ref/L)^2")
    level, automatic = (args.level, False) if args.level is not None else choose_level(data, box, args.min_triangles)
    if automatic:
        print(f"Q barely reaches the paper's {PAPER_LEVEL:g} (U_ref/L)^2 at this resolution "
              f"(largest {peak_q(data):.3g}): drawing Q = {level:g} (U_ref/L)^2 instead")
    surfaces = q_surfaces(data, level, 1, box)
    counts = {name: len(f) for name, (_, f) in surfaces.items()}
    total = sum(counts.values())
    print(f"isosurface Q = {level:g} (U_ref/L)^2 = {level * unit:.6g} lattice: "
          f"{total} triangles (" + ", ".join(f"{n} {c}" for n, c in counts.items()) + ")")
    if total == 0:
        print(f"{args.fields}: the isosurface Q = {level:g} (U_ref/L)^2 is empty in the region "
              "drawn; nothing written (try a lower --level)", file=sys.stderr)
        return 1
    step = 1
    while total > args.max_triangles and step < 8:
        step += 1
        surfaces = q_surfaces(data, level, step, box)
        total = sum(len(f) for _, f in surfaces.values())
        print(f"drawn with marching-cubes step_size {step}: {total} triangles")
    t = data["attrs"].get("t_over_T")
    title = f"Q = {level:g} $(U_\\mathrm{{ref}}/L)^2$" + (f", t/T = {t:.3g}" if t else "")
    if automatic:
        title += f"\n(chosen automatically: the paper's {PAPER_LEVEL:g} gives almost no " \
                 f"surface at L = {data['attrs']['L_cells']:g})"
    for path in render(data, surfaces, args.output, args.view, box, title):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(run(main))
