"""The mesh files medialhex writes, read back by meshio (Debian's python3-meshio), as a solver's
pre-processor would: every format holds the mesh's hexes and nodes, and the formats with
groups hold the report's groups (hex.groups), each with its quads.

    python3 formats_read_back.py MEDIALHEX_BINARY
"""
import json
import os
import subprocess
import sys
import tempfile

import meshio


def counts(mesh):
    out = {}
    for block in mesh.cells:
        out[block.type] = out.get(block.type, 0) + len(block.data)
    return out


def main():
    binary = sys.argv[1]
    failures = []

    def check(ok, what):
        if not ok:
            failures.append(what)

    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "out")
        subprocess.run([binary, "run", "builtin:half_disc", "-q", "--format", "msh41,inp,vtk,su2", "-o", out],
                       check=True, stdout=subprocess.DEVNULL)
        report = json.load(open(os.path.join(out, "report.json")))
        hexes, nodes = report["hex"]["count"], report["hex"]["nodes"]
        groups = report["hex"]["groups"]
        surfaces = {g["name"]: g["quads"] for g in groups["surfaces"]}
        quads = sum(surfaces.values())
        lines = sum(g["lines"] for g in groups["curves"])
        check(len(surfaces) > 0 and lines > 0, "the report lists surface and curve groups")
        for name in ("mesh.msh", "mesh.inp", "mesh.vtk", "mesh.su2"):
            mesh = meshio.read(os.path.join(out, name))
            c = counts(mesh)
            check(c.get("hexahedron") == hexes, f"{name}: {c.get('hexahedron')} hexes, not {hexes}")
            check(len(mesh.points) == nodes, f"{name}: {len(mesh.points)} nodes, not {nodes}")
            check(c.get("quad") == quads, f"{name}: {c.get('quad')} quads, not {quads}")
        # Groups by name: Gmsh's and Abaqus's physical groups and element sets.
        for name in ("mesh.msh", "mesh.inp"):
            mesh = meshio.read(os.path.join(out, name))
            names = set(mesh.cell_sets) | set(mesh.field_data)
            for group in list(surfaces) + [g["name"] for g in groups["volumes"]]:
                check(group in names, f"{name}: no group {group}")
        inp = meshio.read(os.path.join(out, "mesh.inp"))
        for group, n in surfaces.items():
            size = sum(len(ids) for ids in inp.cell_sets.get(group, []))
            check(size == n, f"mesh.inp: group {group} has {size} elements, not {n}")
        # SU2: one marker per surface group, with its quads.
        su2 = open(os.path.join(out, "mesh.su2")).read().split()
        markers = [su2[i + 1] for i, w in enumerate(su2) if w == "MARKER_TAG="]
        check(markers == list(surfaces), f"mesh.su2: markers {markers}, not {list(surfaces)}")
    for f in failures:
        print("FAIL:", f)
    print(f"{'ok' if not failures else 'failed'}: mesh files read back by meshio {meshio.__version__}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
