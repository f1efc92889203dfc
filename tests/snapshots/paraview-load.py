"""Run by pvpython (Debian python3-paraview) for snapshot-readers: loads every
snapshot_NNN.xmf of run dir argv[1] (argv[2] of them) and snapshots.xmf, each step of it,
with ParaView's "XDMF Reader", and prints one JSON line of what it found: per grid the
points, the arrays (name: components), radius and group; and the collection's times."""
import json
import sys
from pathlib import Path

from paraview import servermanager
from paraview.simple import XDMFReader
from vtk.util.numpy_support import vtk_to_numpy


def grid(reader, time=None):
    reader.UpdatePipeline() if time is None else reader.UpdatePipeline(time)
    data = servermanager.Fetch(reader)
    pd = data.GetPointData()
    arrays = {pd.GetArrayName(i): pd.GetArray(i).GetNumberOfComponents()
              for i in range(pd.GetNumberOfArrays())}
    return {"points": vtk_to_numpy(data.GetPoints().GetData()).tolist(),
            "arrays": arrays,
            "radius": vtk_to_numpy(pd.GetArray("radius")).tolist(),
            "group": vtk_to_numpy(pd.GetArray("group")).tolist()}


run, count = Path(sys.argv[1]), int(sys.argv[2])
singles = [grid(XDMFReader(FileNames=[str(run / f"snapshot_{k:03d}.xmf")])) for k in range(count)]
collection = XDMFReader(FileNames=[str(run / "snapshots.xmf")])
collection.UpdatePipelineInformation()
times = list(collection.TimestepValues)
print(json.dumps({"singles": singles,
                  "collection": {"times": times, "steps": [grid(collection, t) for t in times]}}))
