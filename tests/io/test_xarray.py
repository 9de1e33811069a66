#!/usr/bin/python3
"""xarray (engine h5netcdf, no options) on a short run's forces.h5 and field files: variables
over named dimensions with coordinates, units and long_name on every variable, an integer step,
root attributes naming the case, the model and the code.   Usage: test_xarray.py RUN_DIR
"""
import glob
import os
import sys
import warnings

import numpy as np
import xarray as xr

warnings.simplefilter("ignore")
run_dir = sys.argv[1]
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


def described(ds, where):
    for name, v in {**ds.data_vars, **ds.coords}.items():
        check("units" in v.attrs and "long_name" in v.attrs, f"{where}: {name} lacks units/long_name")


forces = xr.open_dataset(os.path.join(run_dir, "forces.h5"), engine="h5netcdf")
check(np.issubdtype(forces["step"].dtype, np.integer), f"step is {forces['step'].dtype}")
check(forces["CL"].dims == ("step",), f"CL dims {forces['CL'].dims}")
check(int(forces["step"][-1]) == 180 and forces.sizes["step"] == 180,
      "forces.h5 after the restart: steps 1 .. 180 without gaps or duplicates")
for a in ("case", "model", "code_version", "Re", "alpha_deg", "U_ref", "L_cells"):
    check(a in forces.attrs, f"forces.h5 lacks attribute {a}")
described(forces, "forces.h5")

path = sorted(glob.glob(os.path.join(run_dir, "fields", "fields_*.h5")))[-1]
root = xr.open_dataset(path, engine="h5netcdf")
check(root["points"].dims == ("point", "component"), f"points dims {root['points'].dims}")
check(set(np.unique(root["points_part"].values)) == {0, 1, 2}, "points_part not 0, 1, 2")
check(np.issubdtype(np.asarray(root.attrs["step"]).dtype, np.integer), "field step not integer")
for a in ("case", "model", "code_version", "config", "t_over_T"):
    check(a in root.attrs, f"{path} lacks attribute {a}")
described(root, path)
for level in ("coarse", "fine"):
    g = xr.open_dataset(path, engine="h5netcdf", group=level)
    check(g["u"].dims == ("z", "y", "x", "component"), f"{level} u dims {g['u'].dims}")
    origin, spacing = g.attrs["origin"], g.attrs["spacing"]
    for a, axis in enumerate("xyz"):
        want = origin[a] + spacing[a] * np.arange(g.sizes[axis])
        check(np.allclose(g[axis].values, want), f"{level} {axis} coordinates")
    described(g, f"{path}:{level}")
    # A point picked by coordinate is the one h5py indexes.
    x = float(g["x"][3]); value = float(g["p"].sel(x=x).isel(y=2, z=1))
    check(value == float(g["p"].values[1, 2, 3]), f"{level}: sel by coordinate")
coarse = xr.open_dataset(path, engine="h5netcdf", group="coarse")
check(coarse["vtkGhostType"].dims == ("zc", "yc", "xc"), "vtkGhostType dims")
check(int((coarse["vtkGhostType"] == 32).sum()) > 0, "no hidden coarse cell")
print(f"forces.h5: {forces.sizes['step']} rows; {path}: opened, coordinates and units checked")
sys.exit(1 if failures else 0)
