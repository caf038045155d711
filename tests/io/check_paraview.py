"""Open a liqsph XDMF sidecar with ParaView's default reader (run under pvpython) and check
that every snapshot shows up with all its particles as points and Polyvertex cells.

Usage: pvpython check_paraview.py RESULTS.xdmf EXPECTED_SNAPSHOTS EXPECTED_PARTICLES
Exit codes: 0 ok, 1 mismatch, 77 paraview.simple not importable (CTest skip).
"""
import sys

try:
    from paraview import servermanager
    from paraview.simple import OpenDataFile
except ImportError as exc:  # pragma: no cover - depends on the interpreter
    print(f"skipping: paraview not importable ({exc})")
    sys.exit(77)


def first_block(data):
    while data is not None and data.IsA("vtkMultiBlockDataSet"):
        data = data.GetBlock(0)
    return data


def main():
    path, snapshots, particles = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    reader = OpenDataFile(path)
    times = list(reader.TimestepValues)
    print(f"reader {reader.GetXMLName()}, times {times}")
    problems = []
    if len(times) != snapshots:
        problems.append(f"{len(times)} time steps, expected {snapshots}")
    for t in times:
        reader.UpdatePipeline(t)
        block = first_block(servermanager.Fetch(reader))
        points = block.GetNumberOfPoints() if block else 0
        cells = block.GetNumberOfCells() if block else 0
        pd = block.GetPointData() if block else None
        arrays = [pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())] if pd else []
        print(f"  t={t:g}: {points} points, {cells} cells, arrays {arrays}")
        if points != particles or cells != particles:
            problems.append(f"t={t:g}: {points} points / {cells} cells, expected {particles}")
        if not arrays:
            problems.append(f"t={t:g}: no point arrays")
    for p in problems:
        print(f"PROBLEM: {p}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
