#!/usr/bin/env python3
"""Parses every .xmf given as XML and checks that each HDF reference names an existing
dataset of the right shape (h5py: run with Debian's /usr/bin/python3)."""
import sys
import xml.etree.ElementTree as ET

import h5py

ok = True
for xmf in sys.argv[1:]:
    root = ET.parse(xmf).getroot()
    for item in root.iter("DataItem"):
        if item.get("Format") != "HDF":
            continue
        name, dataset = item.text.strip().split(":")
        dims = tuple(int(d) for d in item.get("Dimensions").split())
        with h5py.File(xmf.rsplit("/", 1)[0] + "/" + name if "/" in xmf else name, "r") as f:
            shape = f[dataset].shape
        if shape != dims:
            print(f"{xmf}: {dataset} has shape {shape}, the XDMF says {dims}")
            ok = False
    print(f"{xmf}: parsed, {sum(1 for _ in root.iter('Grid'))} grids")
sys.exit(0 if ok else 1)
