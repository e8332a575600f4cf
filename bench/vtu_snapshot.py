"""Read one of crater's ASCII VTU snapshots (`"run": {"snapshots": N}`) into numpy arrays.

read_vtu(path) gives each point-data array by its name (velocity as N x 3), the positions as
"x" (N x 3) and the snapshot's time as "t" (seconds). Used by the bench/ scripts that look
inside a run.
"""
import re

import numpy as np


def read_vtu(path):
    text = open(path).read()
    out = {}
    for m in re.finditer(r'<DataArray type="Float64" Name="(\w+)"(?: NumberOfComponents="(\d)")? '
                         r'format="ascii">\n(.*?)</DataArray>', text, re.S):
        a = np.array(m.group(3).split(), float)
        out[m.group(1)] = a.reshape(-1, int(m.group(2))) if m.group(2) else a
    pts = re.search(r'<Points>.*?format="ascii">\n(.*?)</DataArray>', text, re.S)
    out["x"] = np.array(pts.group(1).split(), float).reshape(-1, 3)
    t = re.search(r'Name="TimeValue"[^>]*>\s*([^<\s]+)', text)
    out["t"] = float(t.group(1)) if t else float("nan")
    return out
