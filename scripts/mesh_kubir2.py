#!/usr/bin/env python3
"""Solid mesh of the KUBIR-2 arm's joint housings with Gmsh, at the element count of Table 5.2.

Lim, "Two Arms Design and Dynamic Analysis of Biped Walking Robot", M.S. thesis, Korea Maritime University,
2007, Table 5.2: the mechanism parts meshed with 104,642 SOLID elements, the links with 360 BEAM elements.
This script meshes the housings of the arm geometry file (data/kubir2_structure.toml: the same blocks as the
beam/hex model, at the same places along x) with second-order tetrahedra (tet10), choosing the mesh size so
that the element count is within --tolerance of --elements; the links stay beams (the Rust side,
`biped_cosim::arm::structure::Geometry::build_solid`, adds them).

Output: Gmsh MSH 4.1 ASCII with, per housing NAME, the physical volume NAME and the physical surfaces
NAME_root (x = start face) and NAME_tip (x = end face). Prints one line:
`elements N nodes M size_mm H` (the size is Gmsh's Mesh.MeshSizeMax).
"""
import argparse
import math
import sys
import tomllib

import gmsh


def housings(geometry_path):
    with open(geometry_path, "rb") as f:
        geo = tomllib.load(f)
    out, x = [], 0.0
    for p in geo["parts"]:
        if p["kind"] == "housing":
            out.append((p["name"], x, p["length"], p["width"], p["height"]))
        x += p["length"]
    if not out:
        sys.exit(f"{geometry_path}: no housing parts")
    return out


def build(parts):
    gmsh.model.add("kubir2_housings")
    occ = gmsh.model.occ
    tags = [(name, occ.addBox(x0, -w / 2, -h / 2, length, w, h), x0, length) for name, x0, length, w, h in parts]
    occ.synchronize()
    for name, vol, x0, length in tags:
        gmsh.model.addPhysicalGroup(3, [vol], name=name)
        faces = [s for d, s in gmsh.model.getBoundary([(3, vol)], oriented=False) if d == 2]
        for suffix, xf in (("root", x0), ("tip", x0 + length)):
            f = [s for s in faces if abs(gmsh.model.occ.getCenterOfMass(2, s)[0] - xf) < 1e-9]
            if len(f) != 1:
                sys.exit(f"housing {name}: expected one face at x = {xf}, found {len(f)}")
            gmsh.model.addPhysicalGroup(2, f, name=f"{name}_{suffix}")


def mesh_count(h):
    gmsh.model.mesh.clear()
    gmsh.option.setNumber("Mesh.MeshSizeMax", h)
    gmsh.option.setNumber("Mesh.MeshSizeMin", 0.5 * h)
    gmsh.model.mesh.generate(3)
    return len(gmsh.model.mesh.getElementsByType(4)[0])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--geometry", default="data/kubir2_structure.toml", help="arm geometry TOML (%(default)s)")
    ap.add_argument("--elements", type=int, default=104642,
                    help="target number of solid elements (Table 5.2: %(default)s)")
    ap.add_argument("--tolerance", type=float, default=0.03,
                    help="relative tolerance on the count (%(default)s; else the closest try within 10 %%)")
    ap.add_argument("--out", required=True, help="output .msh file")
    ap.add_argument("--threads", type=int, default=1,
                    help="Gmsh threads (%(default)s; with more, the mesh and its count vary from run to run)")
    a = ap.parse_args()
    if a.elements < 100:
        sys.exit(f"--elements {a.elements}: at least 100 are needed for a solid mesh of the housings")
    parts = housings(a.geometry)
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.option.setNumber("General.NumThreads", a.threads)
    gmsh.option.setNumber("Mesh.Algorithm3D", 1)
    build(parts)
    volume = sum(length * w * h for _, _, length, w, h in parts)
    # A regular tetrahedron of edge h has volume h^3 / (6 sqrt 2); Gmsh's tetrahedra are about 1.5x smaller.
    h = (volume * 1.5 / (a.elements * 6 * math.sqrt(2))) ** (1 / 3) * 1.5
    tried = []
    for _ in range(12):
        n = mesh_count(h)
        tried.append((h, n))
        if abs(n / a.elements - 1) <= a.tolerance:
            break
        # Secant step on log n(log h) from the last two tries (slope about -3), plain h^-3 scaling at first.
        slope = -3.0
        if len(tried) > 1:
            (h0, n0), (h1, n1) = tried[-2], tried[-1]
            if h0 != h1 and n0 != n1:
                slope = min(-1.0, max(-6.0, math.log(n1 / n0) / math.log(h1 / h0)))
        h *= (a.elements / n) ** (1 / slope)
    else:
        # Edge subdivisions are integers, so the count jumps; take the closest try.
        h, n = min(tried, key=lambda t: abs(t[1] / a.elements - 1))
        if abs(n / a.elements - 1) > 0.10:
            sys.exit(f"could not reach {a.elements} elements within 10 %: tried (h m, n) {tried}")
        n = mesh_count(h)
        if abs(n / a.elements - 1) > 0.10:
            sys.exit(f"meshing again at h = {h} m gave {n} elements, not within 10 % of {a.elements}")
    gmsh.model.mesh.setOrder(2)
    n_el = len(gmsh.model.mesh.getElementsByType(11)[0])
    n_nodes = len(gmsh.model.mesh.getNodes()[0])
    gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
    gmsh.option.setNumber("Mesh.Binary", 0)
    gmsh.write(a.out)
    gmsh.finalize()
    print(f"elements {n_el} nodes {n_nodes} size_mm {h * 1e3:.3f}")


if __name__ == "__main__":
    main()
