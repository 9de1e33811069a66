"""Headless figure output shared by the plotting scripts: selects matplotlib's Agg backend
before pyplot is imported and saves a figure as PNG, and as PDF too when asked for one."""

import pathlib

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)


def save_figure(fig, path, dpi=150):
    """Writes `path` (format from its suffix). For a .pdf, also writes the .png beside it, so
    every figure exists as a PNG. Returns the paths written."""
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    written = []
    if path.suffix.lower() == ".pdf":
        fig.savefig(path, format="pdf")
        written.append(path)
        path = path.with_suffix(".png")
    fig.savefig(path, dpi=dpi)
    written.append(path)
    plt.close(fig)
    return written
