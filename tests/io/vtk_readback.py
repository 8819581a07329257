# SPDX-License-Identifier: MIT
"""Reads the files of tests/io/vtk_write.cpp back with VTK's own reader.

Usage: vtk_readback.py <directory>   (run with an interpreter that has the vtk module,
Debian's python3-vtk9: /usr/bin/python3)

Checks the .pvd (plain XML: frames, parts, timesteps, files), then every .vtp through
vtkXMLPolyDataReader: no reader error, the counts of points, verts and lines, each field's
name, type and components, and the values listed in expected.txt within 1e-12 relative.
Exits 1 with a message per failed check.
"""

import math
import os
import sys
import xml.etree.ElementTree as ET

import vtk

REL_TOL = 1e-12  # double data round-trips exactly; the margin covers the text of expected.txt

PARTICLE_FIELDS = {  # name: (components, kind)
    "id": (1, "uint64"),
    "radius": (1, "double"),
    "velocity": (3, "double"),
    "angular_velocity": (3, "double"),
    "force": (3, "double"),
    "stress": (9, "double"),
    "motion": (1, "integer"),
}
BOND_FIELDS = {
    "intact": (1, "uint8"),
    "normal_force": (1, "double"),
    "shear_force": (1, "double"),
    "moment": (1, "double"),
    "utilisation": (1, "double"),
}

failures = []


def fail(message):
    failures.append(message)
    print("FAIL: " + message, file=sys.stderr)


def close(a, b):
    return a == b or abs(a - b) <= REL_TOL * max(abs(a), abs(b))


def read_expected(path):
    out = {}
    with open(path) as f:
        for line in f:
            words = line.split()
            if not words:
                continue
            if words[0] in ("particle", "bond"):
                out[(words[0], int(words[1]), words[2])] = [float(w) for w in words[3:]]
            else:
                out[words[0]] = words[1:]
    return out


class ErrorCatcher:
    """Collects the error and warning events of a VTK object."""

    def __init__(self):
        self.events = []

    def __call__(self, obj, event):
        self.events.append(event)


def read_polydata(path):
    reader = vtk.vtkXMLPolyDataReader()
    catcher = ErrorCatcher()
    reader.AddObserver("ErrorEvent", catcher)
    reader.AddObserver("WarningEvent", catcher)
    reader.SetFileName(path)
    reader.Update()
    if catcher.events:
        fail("{}: the reader reported {}".format(path, ", ".join(catcher.events)))
    return reader.GetOutput()


def type_ok(array, kind):
    t = array.GetDataType()
    if kind == "double":
        return t == vtk.VTK_DOUBLE
    if kind == "uint8":
        return t == vtk.VTK_UNSIGNED_CHAR
    if kind == "uint64":
        return array.GetDataTypeSize() == 8 and t in (vtk.VTK_UNSIGNED_LONG, vtk.VTK_UNSIGNED_LONG_LONG)
    if kind == "integer":
        return t in (vtk.VTK_CHAR, vtk.VTK_SIGNED_CHAR, vtk.VTK_UNSIGNED_CHAR, vtk.VTK_SHORT,
                     vtk.VTK_UNSIGNED_SHORT, vtk.VTK_INT, vtk.VTK_UNSIGNED_INT, vtk.VTK_LONG,
                     vtk.VTK_UNSIGNED_LONG, vtk.VTK_LONG_LONG, vtk.VTK_UNSIGNED_LONG_LONG)
    return False


def check_fields(path, data, fields, tuples):
    for name, (components, kind) in fields.items():
        array = data.GetArray(name)
        if array is None:
            fail("{}: no array '{}'".format(path, name))
            continue
        if array.GetNumberOfComponents() != components:
            fail("{}: '{}' has {} components, not {}".format(path, name, array.GetNumberOfComponents(), components))
        if array.GetNumberOfTuples() != tuples:
            fail("{}: '{}' has {} tuples, not {}".format(path, name, array.GetNumberOfTuples(), tuples))
        if not type_ok(array, kind):
            fail("{}: '{}' is {}, not {}".format(path, name, array.GetDataTypeAsString(), kind))


def check_values(path, data, what, index, expected):
    for key, values in expected.items():
        if not isinstance(key, tuple) or key[0] != what or key[1] != index:
            continue
        name = key[2]
        array = data.GetArray(name)
        if array is None:
            continue  # reported by check_fields
        got = [array.GetComponent(index, c) for c in range(array.GetNumberOfComponents())]
        if len(got) != len(values) or not all(close(g, v) for g, v in zip(got, values)):
            fail("{}: {} {} '{}' is {}, expected {}".format(path, what, index, name, got, values))


def check_cells(path, cells, count, per_cell, what):
    if cells.GetNumberOfCells() != count:
        fail("{}: {} {}, not {}".format(path, cells.GetNumberOfCells(), what, count))
        return
    ids = vtk.vtkIdList()
    cells.InitTraversal()
    while cells.GetNextCell(ids):
        if ids.GetNumberOfIds() != per_cell:
            fail("{}: a cell of {} with {} points".format(path, what, ids.GetNumberOfIds()))
            return


def main():
    if len(sys.argv) != 2:
        print("usage: vtk_readback.py <directory>", file=sys.stderr)
        return 2
    directory = sys.argv[1]
    expected = read_expected(os.path.join(directory, "expected.txt"))
    n_points = int(expected["points"][0])
    n_lines = int(expected["lines"][0])

    # the collection: every frame, particles as part 0 and bonds as part 1
    pvd = os.path.join(directory, expected["collection"][0])
    root = ET.parse(pvd).getroot()
    if root.tag != "VTKFile" or root.get("type") != "Collection":
        fail("{}: not a VTK collection".format(pvd))
    datasets = root.findall("./Collection/DataSet")
    frames = int(expected["frames"][0])
    times = [float(t) for t in expected["times"]]
    if any(b <= a for a, b in zip(times, times[1:])):
        fail("expected.txt: the frame times {} do not increase".format(times))
    if len(datasets) != 2 * frames:
        fail("{}: {} data sets, expected {}".format(pvd, len(datasets), 2 * frames))
    for k, ds in enumerate(datasets):
        frame, part = divmod(k, 2)
        if ds.get("part") != str(part):
            fail("{}: data set {} is part {}, expected {}".format(pvd, k, ds.get("part"), part))
        if frame < len(times) and not close(float(ds.get("timestep")), times[frame]):
            fail("{}: data set {} at timestep {}, expected {!r}".format(pvd, k, ds.get("timestep"), times[frame]))
        want = "lattice_{}_{:06d}.vtp".format("particles" if part == 0 else "bonds", frame)
        if ds.get("file") != want:
            fail("{}: data set {} names {}, expected {}".format(pvd, k, ds.get("file"), want))
        path = os.path.join(directory, ds.get("file"))
        if not os.path.isfile(path):
            fail("{}: {} is missing".format(pvd, path))
            continue
        poly = read_polydata(path)
        if poly.GetNumberOfPoints() != n_points:
            fail("{}: {} points, expected {}".format(path, poly.GetNumberOfPoints(), n_points))
        if part == 0:
            check_cells(path, poly.GetVerts(), n_points, 1, "verts")
            check_fields(path, poly.GetPointData(), PARTICLE_FIELDS, n_points)
        else:
            check_cells(path, poly.GetLines(), n_lines, 2, "lines")
            check_fields(path, poly.GetCellData(), BOND_FIELDS, n_lines)

    # the last frame's values
    particles_path = os.path.join(directory, expected["particles_file"][0])
    particles = read_polydata(particles_path)
    for index in sorted({key[1] for key in expected if isinstance(key, tuple) and key[0] == "particle"}):
        check_values(particles_path, particles.GetPointData(), "particle", index, expected)
    first = [float(v) for v in expected["first_point"]]
    got = list(particles.GetPoint(0))
    if not all(close(g, v) for g, v in zip(got, first)):
        fail("{}: point 0 at {}, expected {}".format(particles_path, got, first))

    bonds_path = os.path.join(directory, expected["bonds_file"][0])
    bonds = read_polydata(bonds_path)
    for index in sorted({key[1] for key in expected if isinstance(key, tuple) and key[0] == "bond"}):
        check_values(bonds_path, bonds.GetCellData(), "bond", index, expected)
    intact = bonds.GetCellData().GetArray("intact")
    if intact is not None:
        count = sum(int(intact.GetComponent(b, 0)) for b in range(intact.GetNumberOfTuples()))
        if count != int(expected["intact"][0]):
            fail("{}: {} intact bonds, expected {}".format(bonds_path, count, expected["intact"][0]))
        if count == intact.GetNumberOfTuples():
            fail("{}: no broken bond in the last frame".format(bonds_path))
    # a bond's line joins its two particles: the stress field sits on the same points
    if bonds.GetNumberOfPoints() == particles.GetNumberOfPoints():
        for i in range(particles.GetNumberOfPoints()):
            if particles.GetPoint(i) != bonds.GetPoint(i):
                fail("{}: point {} differs from the particles' file".format(bonds_path, i))
                break
    for name in ("stress",):
        array = particles.GetPointData().GetArray(name)
        if array is not None:
            for i in range(array.GetNumberOfTuples()):
                t = [array.GetComponent(i, c) for c in range(9)]
                if not (close(t[1], t[3]) and close(t[2], t[6]) and close(t[5], t[7])) or any(
                        math.isnan(x) for x in t):
                    fail("{}: stress of point {} is not symmetric: {}".format(particles_path, i, t))
                    break

    if failures:
        print("vtk_readback: {} check(s) failed".format(len(failures)), file=sys.stderr)
        return 1
    print("vtk_readback: {} data sets and the expected values read back".format(len(datasets)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
