"""Velocity-vector slices of a field file in the manner of the paper's figure 8.

Reads fields/fields_<step>.h5 (groups `coarse` and `fine` with u, p, Q, origin, spacing; the
Lagrangian `points`) and draws the in-plane velocity vectors on a plane through the domain
centre -- by default the x-y plane through the revolving model's axis, as in figure 8 --
coloured by the flow speed |u|/U_ref. By default a window of +-2L around the body with a
vector every L/5 (the paper's 8 cells at L = 40); --half-width and --every change them,
--whole draws the entire plane. Where the fine
block covers the plane its velocities are drawn, the coarse level's elsewhere; the wing and
rod points are projected onto the plane in red and the fine block's outline is dashed.

    /usr/bin/python3 -m postprocess.fields OUT/fields/fields_60000.h5 -o slice.png
        [--plane z|y|x] [--at POSITION_IN_FINE_CELLS] [--every CELLS] [--half-width 2 | --whole]

`load_fields(path)` is the reader the other scripts share.
"""

import argparse
import math
import sys

import h5py
import numpy as np

from .h5attrs import attr_float, attr_str, attr_vector
from .inputs import HelpFormatter, require_h5, run

LEVELS = ("coarse", "fine")  # coarsest first: finer levels are drawn over coarser ones
DATASETS = ("u", "p", "Q")
AXIS = {"x": 0, "y": 1, "z": 2}
# plane (its normal) -> (horizontal, vertical) world axes of the drawing
PLANE_AXES = {"z": (0, 1), "y": (0, 2), "x": (2, 1)}


def load_fields(path, names=DATASETS, box=None):
    """A field file as numpy arrays:
    {"levels": {"coarse": level, "fine": level}, "attrs": {step, t_over_T, U_ref, L_cells},
     "points": (N, 3) array or None, "points_part": (N,) array or None}, with each level
    {"u": (nz, ny, nx, 3), "p": (nz, ny, nx), "Q": (nz, ny, nx) (those of `names` present),
     "origin": (3,) x y z position of node (0, 0, 0) in fine cells, "spacing": (3,) fine cells
     per node, "shape": (3,) node counts nx ny nz, "Q_convention": str}. Positions are in
    fine cells throughout.
    `box` = (lo, hi), two x y z triples in fine cells (infinite values allowed), reads only
    the nodes within one node spacing of that box: the origin is shifted to match, and a
    level missing the box is left out. Big runs need it: a coarse level at L = 120 holds
    720^3 nodes."""
    out = {"levels": {}, "attrs": {}, "points": None, "points_part": None}
    with h5py.File(path, "r") as f:
        for name in ("step", "t_over_T", "U_ref", "L_cells"):
            if name in f.attrs:
                out["attrs"][name] = attr_float(f.attrs, name)
        for name in LEVELS:
            if name not in f:
                continue
            level = _read_level(f[name], names, box)
            if level is not None:
                out["levels"][name] = level
        if "points" in f:
            out["points"] = np.asarray(f["points"][...], dtype=np.float64).reshape(-1, 3)
        if "points_part" in f:
            out["points_part"] = np.asarray(f["points_part"][...]).reshape(-1)
    if not out["levels"]:
        raise ValueError(f"{path}: no level (coarse, fine) holds data" +
                         (" in the box asked for" if box is not None else ""))
    return out


def _read_level(group, names, box):
    origin = attr_vector(group.attrs, "origin", 3)
    spacing = attr_vector(group.attrs, "spacing", 3)
    shape_zyx = None
    for name in DATASETS:
        if name in group:
            shape_zyx = group[name].shape[:3]
            break
    if shape_zyx is None:
        return None
    n_xyz = np.array(shape_zyx[::-1])
    lo_i, hi_i = np.zeros(3, dtype=int), n_xyz.copy()
    if box is not None:
        lo, hi = np.asarray(box[0], float), np.asarray(box[1], float)
        # the nodes within one spacing of the box: those around its faces come too
        f_lo = np.clip((lo - origin) / spacing - 1, -2, n_xyz + 2)  # infinite sides clip
        f_hi = np.clip((hi - origin) / spacing + 1, -2, n_xyz + 2)
        lo_i = np.maximum(0, np.ceil(f_lo - 1e-9).astype(int))
        hi_i = np.minimum(n_xyz, np.floor(f_hi + 1e-9).astype(int) + 1)
        if np.any(hi_i <= lo_i):
            return None
    window = (slice(lo_i[2], hi_i[2]), slice(lo_i[1], hi_i[1]), slice(lo_i[0], hi_i[0]))
    level = {"origin": origin + lo_i * spacing, "spacing": spacing, "shape": hi_i - lo_i,
             "Q_convention": attr_str(group.attrs, "Q_convention", "")}
    for name in names:
        if name in group:
            level[name] = np.asarray(group[name][window])
    return level


def level_shape(level):
    """Node counts (nx, ny, nz) of a level."""
    return np.asarray(level["shape"])


def level_extent(level):
    """Positions (lo, hi) of a level's first and last nodes, x y z, in fine cells."""
    lo = level["origin"]
    return lo, lo + (level_shape(level) - 1) * level["spacing"]


def coarsest_level(data):
    """The coarsest level of `data` present: the one that spans the domain."""
    return data["levels"][next(n for n in LEVELS if n in data["levels"])]


def domain_centre(data):
    """Centre of the coarsest level's nodes: the body centre in x and z (DESIGN section 2)."""
    lo, hi = level_extent(coarsest_level(data))
    return 0.5 * (lo + hi)


def body_centre(data):
    """The centre of the Lagrangian points' bounding box (the body), else the domain centre."""
    pts = data["points"]
    if pts is not None and len(pts):
        return 0.5 * (pts.min(axis=0) + pts.max(axis=0))
    return domain_centre(data)


def slice_level(level, plane, at, name="u"):
    """The level's `name` on the plane normal to `plane` at position `at` (fine cells),
    linearly interpolated between the two node planes around it. Returns (h, v, values):
    node positions along the drawing's horizontal and vertical axes (PLANE_AXES) and values
    indexed [v, h, ...]; None when `at` lies outside the level."""
    normal = AXIS[plane]
    ah, av = PLANE_AXES[plane]
    lo, hi = level_extent(level)
    tol = 1e-9 * max(1.0, abs(at))
    if at < lo[normal] - tol or at > hi[normal] + tol:
        return None
    arr = level[name]
    n = level_shape(level)[normal]
    f = 0.0 if n == 1 else (at - lo[normal]) / level["spacing"][normal]
    i0 = int(min(max(math.floor(f), 0), max(n - 2, 0)))
    w = f - i0 if n > 1 else 0.0
    axis_in_array = 2 - normal  # arrays are (z, y, x, ...)
    a0 = np.take(arr, i0, axis=axis_in_array).astype(np.float64)
    a1 = np.take(arr, min(i0 + 1, n - 1), axis=axis_in_array).astype(np.float64)
    values = (1 - w) * a0 + w * a1
    # the remaining array axes are the other two world axes, slowest (largest index) first
    rest = [a for a in (2, 1, 0) if a != normal]
    if rest != [av, ah]:
        values = np.swapaxes(values, 0, 1)
    h = lo[ah] + level["spacing"][ah] * np.arange(level_shape(level)[ah])
    v = lo[av] + level["spacing"][av] * np.arange(level_shape(level)[av])
    return h, v, values


def _bilinear(h, v, values, ph, pv):
    """values[v, h, ...] at the points (ph, pv), clamped to the nodes."""
    def index(nodes, p):
        if nodes.size == 1:
            return np.zeros(p.shape, dtype=int), np.zeros(p.shape)
        f = np.clip((p - nodes[0]) / (nodes[1] - nodes[0]), 0, nodes.size - 1)
        i = np.minimum(np.floor(f).astype(int), nodes.size - 2)
        return i, f - i
    i, wi = index(h, ph)
    j, wj = index(v, pv)
    i1 = np.minimum(i + 1, h.size - 1)
    j1 = np.minimum(j + 1, v.size - 1)
    if values.ndim == 3:
        wi, wj = wi[..., None], wj[..., None]
    return ((1 - wj) * ((1 - wi) * values[j, i] + wi * values[j, i1]) +
            wj * ((1 - wi) * values[j1, i] + wi * values[j1, i1]))


def sample_plane(data, plane, at, ph, pv, name="u"):
    """`name` at the in-plane points (ph, pv) (fine cells) from the finest level that covers
    each point. Returns (values, level_index) with level_index -1 where no level covers."""
    shape = np.shape(ph)
    values = None
    which = np.full(shape, -1, dtype=int)
    for index, level_name in enumerate(LEVELS):
        level = data["levels"].get(level_name)
        if level is None:
            continue
        cut = slice_level(level, plane, at, name)
        if cut is None:
            continue
        h, v, vals = cut
        eps = 1e-9
        inside = ((ph >= h[0] - eps) & (ph <= h[-1] + eps) &
                  (pv >= v[0] - eps) & (pv <= v[-1] + eps))
        if values is None:
            values = np.full(shape + vals.shape[2:], np.nan)
        values[inside] = _bilinear(h, v, vals, ph[inside], pv[inside])
        which[inside] = index
    if values is None:
        raise ValueError(f"no level reaches the plane {plane} = {at}")
    return values, which


def draw_slice(data, out, plane="z", at=None, every=8.0, half_width=None, arrow=2.0,
               title=None):
    """Draws the velocity slice of `data` (from load_fields) and saves it to `out`.
    `at`: plane position in fine cells (default the domain centre); `every`: vector spacing
    in fine cells; `half_width`: half the side of the window drawn, in L, around the body
    (default the whole plane); `arrow`: length, in vector spacings, of an arrow of
    speed U_ref. Returns the paths written."""
    from .figure_output import plt, save_figure

    attrs = data["attrs"]
    length = attrs.get("L_cells", 1.0)
    u_ref = attrs.get("U_ref", 1.0)
    centre = domain_centre(data)
    normal = AXIS[plane]
    ah, av = PLANE_AXES[plane]
    if at is None:
        at = centre[normal]
    lo, hi = level_extent(coarsest_level(data))
    if half_width is not None:
        body = body_centre(data)
        lo = np.maximum(lo, body - half_width * length)
        hi = np.minimum(hi, body + half_width * length)

    def grid(axis):  # sample positions every `every` cells, one line through the centre
        m0 = math.ceil((lo[axis] - centre[axis]) / every - 1e-9)
        m1 = math.floor((hi[axis] - centre[axis]) / every + 1e-9)
        return centre[axis] + every * np.arange(m0, m1 + 1)

    ph, pv = np.meshgrid(grid(ah), grid(av))
    u, which = sample_plane(data, plane, at, ph, pv)
    ok = which >= 0
    speed = np.linalg.norm(u, axis=-1) / u_ref

    fig, ax = plt.subplots(figsize=(7.0, 6.0))
    q = ax.quiver(ph[ok] / length, pv[ok] / length, u[ok][:, ah] / u_ref, u[ok][:, av] / u_ref,
                  speed[ok], cmap="turbo", angles="xy", scale_units="xy",
                  scale=length / (arrow * every), width=0.0025, pivot="tail", minlength=0)
    fig.colorbar(q, ax=ax, label=r"$|\mathbf{u}|/U_\mathrm{ref}$", shrink=0.85)
    ax.quiverkey(q, 0.86, 1.02, 1.0, r"$U_\mathrm{ref}$", labelpos="W", coordinates="axes")
    fine = data["levels"].get("fine")
    if fine is not None:
        flo, fhi = level_extent(fine)
        if flo[normal] <= at <= fhi[normal]:
            ax.add_patch(plt.Rectangle((flo[ah] / length, flo[av] / length),
                                       (fhi[ah] - flo[ah]) / length,
                                       (fhi[av] - flo[av]) / length, fill=False,
                                       ls="--", lw=0.8, ec="0.5", label="fine block"))
    pts = data["points"]
    if pts is not None and len(pts):
        ax.plot(pts[:, ah] / length, pts[:, av] / length, ".", color="red", ms=1.5,
                label="wing model (projected)")
    names = "xyz"
    ax.set_xlabel(f"${names[ah]}/L$")
    ax.set_ylabel(f"${names[av]}/L$")
    ax.set_aspect("equal")
    ax.set_xlim(lo[ah] / length, hi[ah] / length)
    ax.set_ylim(lo[av] / length, hi[av] / length)
    if plane == "y":  # seen from above: x to the right, z towards the bottom
        ax.invert_yaxis()
    t = attrs.get("t_over_T")
    ax.set_title(title or (f"{names[ah]}-{names[av]} plane, {plane}/L = {at / length:.3g}" +
                           (f", t/T = {t:.3g}" if t is not None else "")), fontsize=10)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="lower left", fontsize=7, framealpha=0.8)
    fig.tight_layout()
    return save_figure(fig, out)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=HelpFormatter)
    parser.add_argument("fields", help="fields_<step>.h5 written by winglbm run")
    parser.add_argument("-o", "--output", required=True, help="PNG (or PDF) to write")
    parser.add_argument("--plane", choices=("z", "y", "x"), default="z",
                        help="normal of the plane: z = x-y plane through the revolution axis "
                             "(default), y = horizontal x-z plane, x = z-y plane")
    parser.add_argument("--at", type=float,
                        help="position of the plane along its normal, in fine cells "
                             "(default: the domain centre)")
    parser.add_argument("--every", type=float,
                        help="vector spacing in fine cells (default: L/5, rounded; the paper "
                             "drew every 8 cells at L = 40)")
    region = parser.add_mutually_exclusive_group()
    region.add_argument("--half-width", type=float, default=2.0,
                        help="draw this many L either side of the body")
    region.add_argument("--whole", action="store_true", help="draw the whole plane")
    parser.add_argument("--arrow", type=float, default=2.0,
                        help="arrow length of speed U_ref, in vector spacings")
    args = parser.parse_args(argv)
    require_h5(args.fields, "field file (fields_<step>.h5)", any_of=LEVELS)
    normal = AXIS[args.plane]
    meta = load_fields(args.fields, names=())
    at = args.at
    if at is None:
        at = domain_centre(meta)[normal]
    every = args.every or max(1.0, round(meta["attrs"].get("L_cells", 40.0) / 5))
    lo, hi = np.full(3, -np.inf), np.full(3, np.inf)
    lo[normal] = hi[normal] = at  # read only the node planes around the slice
    data = load_fields(args.fields, names=("u",), box=(lo, hi))
    half_width = None if args.whole else args.half_width
    for path in draw_slice(data, args.output, args.plane, at, every, half_width, args.arrow):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(run(main))
