"""Run by pvpython (under xvfb-run -a) from test_paraview.py: opens a run's fields.xmf with
each ParaView XDMF reader and prints, as one JSON object, what each one shows (times, blocks,
arrays and their ranges, bounds, cell counts), then renders a Q isosurface to a PNG.

    xvfb-run -a pvpython paraview_probe.py RUN_DIR/fields.xmf OUT.png Q_LEVEL
"""
import json
import sys

from paraview import servermanager
from paraview.simple import (ColorBy, Contour, GetActiveCamera, Threshold, GetActiveViewOrCreate, OpenDataFile, ResetCamera,
                             SaveScreenshot, Show, XDMFReader, Xdmf3ReaderS, Xdmf3ReaderT)


def leaves(data, names=()):
    """(name path, dataset) of every leaf of a multiblock / multipiece tree."""
    if data is None:
        return []
    if data.IsA("vtkDataSet"):
        return [("/".join(n for n in names if n), data)]
    out = []
    multipiece = data.IsA("vtkMultiPieceDataSet")
    count = data.GetNumberOfPieces() if multipiece else data.GetNumberOfBlocks()
    for i in range(count):
        name = None
        if data.HasMetaData(i) and data.GetMetaData(i).Has(data.NAME()):
            name = data.GetMetaData(i).Get(data.NAME())
        child = data.GetPiece(i) if multipiece else data.GetBlock(i)
        out += leaves(child, names + (name or "",))
    return out


def describe(source, time):
    source.UpdatePipeline(time)
    blocks = []
    for name, ds in leaves(servermanager.Fetch(source)):
        arrays = {}
        for kind, fields in (("point", ds.GetPointData()), ("cell", ds.GetCellData())):
            for i in range(fields.GetNumberOfArrays()):
                a = fields.GetArray(i)
                arrays[a.GetName()] = {"kind": kind, "components": a.GetNumberOfComponents(),
                                       "range": [list(a.GetRange(c))
                                                 for c in range(a.GetNumberOfComponents())]}
        blocks.append({"name": name, "type": ds.GetClassName(), "points": ds.GetNumberOfPoints(),
                       "cells": ds.GetNumberOfCells(), "bounds": list(ds.GetBounds()),
                       "ghost_cells": ds.GetCellGhostArray() is not None, "arrays": arrays})
    return blocks


def main():
    xmf, png, q_level = sys.argv[1], sys.argv[2], float(sys.argv[3])
    inner = [float(v) for v in sys.argv[4:10]]  # x0 x1 y0 y1 z0 z1: inside the fine block
    report = {}
    opened = OpenDataFile(xmf)
    times = list(opened.TimestepValues)
    report["OpenDataFile"] = {"reader": opened.GetXMLName(), "times": times,
                              "blocks": describe(opened, times[-1])}
    for label, make in (("XDMFReader", lambda: XDMFReader(FileNames=[xmf])),
                        ("Xdmf3ReaderS", lambda: Xdmf3ReaderS(FileName=xmf)),
                        ("Xdmf3ReaderT", lambda: Xdmf3ReaderT(FileName=xmf))):
        r = make()
        t = list(r.TimestepValues)
        report[label] = {"times": t, "blocks": describe(r, t[-1])}
    # A Q isosurface of the last snapshot, with the wing points, rendered off screen.
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [800, 600]
    view.ViewTime = times[-1]
    contour = Contour(Input=opened, ContourBy=["POINTS", "Q"], Isosurfaces=[q_level])
    contour.UpdatePipeline(times[-1])
    report["contour"] = describe(contour, times[-1])
    # Isosurface points that each piece puts strictly inside the fine block: a coarse piece
    # with some there draws the overlap a second time.
    inside = []
    for _, ds in leaves(servermanager.Fetch(contour)):
        n = 0
        for k in range(ds.GetNumberOfPoints()):
            x = ds.GetPoint(k)
            n += all(inner[2 * a] < x[a] < inner[2 * a + 1] for a in range(3))
        inside.append(n)
    report["contour_inside_fine"] = inside
    Show(contour, view)
    ResetCamera(view)  # framed on the isosurface
    camera = GetActiveCamera()
    camera.Elevation(-60)
    camera.Azimuth(30)
    Show(opened, view).Representation = "Outline"
    # The wing points in red: the only cells with a `part`.
    points = Threshold(Input=opened, Scalars=["POINTS", "part"], LowerThreshold=0,
                       UpperThreshold=3)
    shown = Show(points, view)
    shown.Representation = "Points"
    shown.PointSize = 3
    ColorBy(shown, None)
    shown.AmbientColor = shown.DiffuseColor = [1.0, 0.1, 0.1]
    SaveScreenshot(png, view, ImageResolution=[800, 600])
    print("PARAVIEW_REPORT " + json.dumps(report))


main()
