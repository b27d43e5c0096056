#!/usr/bin/env python3
"""Mesh-scale roughness of the skin in compression: a wrinkling check for a membrane skin.

    python3 tools/study/skin_roughness.py OUT1/gravity_skin.vtu OUT2/gravity_skin.vtu ...

Each file is a <stage>_skin.vtu written by sutura (VtuExporter; rest = position - displacement).
Per skin triangle it computes the principal in-plane stretches l1 <= l2 of the stage and the
smaller principal Kirchhoff tension of the scenes' membrane energy
    W = mu_s/2 (l1^2 + l2^2 - 2 - 2 ln(l1 l2)) + lambda_s/2 (l1 l2 - 1)^2,
    tau1 = mu_s (l1^2 - 1) + lambda_s J (J - 1),   J = l1 l2   (N/m),
averaged to the nodes. A node is "compressed" when tau1 < -0.5 N/m, "tensile" when > 0.5 N/m.
Roughness of a node = its normal displacement minus the mean over its neighbours (m). A smooth
field gives a roughness that falls with the mesh size (about like h^2); wrinkles at the scale
of the mesh (a membrane has no bending stiffness, so compression has no shortest wavelength)
give one that does not fall, and whose sign alternates between neighbours (the neighbour
correlation, sum r_i r_j / sum r_i^2 over neighbouring pairs of the same class, falls from
clearly positive towards zero or below). Fold (fixed) nodes are left out.
Options: --mu-s 28.9 --lambda-s 57.9 (N/m; E = 56 kPa, h = 1.55 mm, nu = 0.5 as in the scenes).
Needs numpy only.
"""
import argparse
import base64
import re
import struct

import numpy as np

TYPES = {"Float64": "<f8", "Int32": "<i4", "Int64": "<i8", "UInt8": "u1"}


def read_vtu(path):
    """The DataArrays of a sutura VTU file (ascii or base64 binary with a UInt64 header)."""
    text = open(path).read()
    arrays = {}
    pattern = r'<DataArray type="(\w+)" Name="([^"]+)"(?: NumberOfComponents="(\d+)")?[^>]*format="(\w+)"[^>]*>(.*?)</DataArray>'
    for match in re.finditer(pattern, text, re.S):
        kind, name, components, fmt, body = match.groups()
        components = int(components or 1)
        if fmt == "ascii":
            values = np.array(body.split(), dtype=TYPES[kind])
        else:
            raw = base64.b64decode(body.strip())
            size = struct.unpack("<Q", raw[:8])[0]
            values = np.frombuffer(raw[8 : 8 + size], dtype=TYPES[kind])
        arrays[name] = values.reshape(-1, components) if components > 1 else values
    return arrays


def triangle_tension(rest, moved, mu_s, lambda_s):
    """Smaller principal Kirchhoff tension (N/m) of one linear triangle."""
    e1, e2 = rest[1] - rest[0], rest[2] - rest[0]
    t1 = e1 / np.linalg.norm(e1)
    n2 = e2 - t1 * (e2 @ t1)
    t2 = n2 / np.linalg.norm(n2)
    dm = np.array([[e1 @ t1, e2 @ t1], [e1 @ t2, e2 @ t2]])
    f = np.column_stack([moved[1] - moved[0], moved[2] - moved[0]]) @ np.linalg.inv(dm)
    l1, l2 = np.sqrt(np.linalg.eigvalsh(f.T @ f))
    j = l1 * l2
    return mu_s * (l1 * l1 - 1) + lambda_s * j * (j - 1)


def report(path, mu_s, lambda_s):
    d = read_vtu(path)
    moved, u = d["position"], d["displacement"]
    rest = moved - u
    triangles = d["connectivity"].reshape(-1, 3)
    n = len(rest)
    normal = np.zeros((n, 3))
    tension = np.zeros(n)
    count = np.zeros(n)
    neighbours = [set() for _ in range(n)]
    edge = []
    for t in triangles:
        a, b, c = rest[t]
        normal[t] += np.cross(b - a, c - a)
        tension[t] += triangle_tension(rest[t], moved[t], mu_s, lambda_s)
        count[t] += 1
        for i in t:
            neighbours[i].update(t)
        edge.append(np.linalg.norm(b - a))
    used = count > 0
    normal[~used] = 1
    normal /= np.linalg.norm(normal, axis=1)[:, None]
    count[~used] = 1
    tension /= count
    un = np.einsum("ij,ij->i", u, normal)
    fold = d.get("region:fold", np.zeros(n)) > 0
    rough = np.zeros(n)
    for i in np.where(used & ~fold)[0]:
        rough[i] = un[i] - np.mean([un[j] for j in neighbours[i] if j != i])
    compressed = used & ~fold & (tension < -0.5)
    tensile = used & ~fold & (tension > 0.5)
    rms = lambda m: np.sqrt(np.mean(rough[m] ** 2)) * 1e6 if m.any() else float("nan")
    print(
        f"| {path} | {np.mean(edge) * 1e3:.2f} | {compressed.sum()} | {rms(compressed):.0f} | "
        f"{correlation(rough, neighbours, compressed):.2f} | {tensile.sum()} | {rms(tensile):.0f} | "
        f"{correlation(rough, neighbours, tensile):.2f} | {tension[used].min():.2f} |"
    )


def correlation(rough, neighbours, members):
    """sum r_i r_j / sum r_i^2 over neighbouring pairs (i, j) both in `members`."""
    num = den = 0.0
    for i in np.where(members)[0]:
        for j in neighbours[i]:
            if j != i and members[j]:
                num += rough[i] * rough[j]
                den += rough[i] ** 2
    return num / den if den > 0 else float("nan")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("files", nargs="+")
    parser.add_argument("--mu-s", type=float, default=28.9)
    parser.add_argument("--lambda-s", type=float, default=57.9)
    args = parser.parse_args()
    print(
        "| file | mean skin edge mm | compressed nodes | roughness um | neighbour correlation "
        "| tensile nodes | roughness um | neighbour correlation | min tension N/m |"
    )
    print("|:---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for path in args.files:
        report(path, args.mu_s, args.lambda_s)


if __name__ == "__main__":
    main()
