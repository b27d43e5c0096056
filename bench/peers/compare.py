#!/usr/bin/python3
"""Compare sutura's and FEniCSx's solutions of the peer-benchmark cap (bench/peers/README.md).

  compare.py --mesh cap.msh --sutura DIR --fenics DIR [--tol 1e-6] [--json OUT.json]
             [--save-sutura U.npy]

Reads the .msh (node coordinates), sutura's DIR/gravity.vtu (point data `displacement`;
points = rest positions) and DIR/metrics.json, and fenics_cap.py's DIR/fenics_u.npy (one row
per .msh node) and DIR/fenics.json. Nodes are matched by their rest coordinates (nearest
.msh node; the match must be exact to 1e-12 m). Prints the agreement
  max over nodes |u_fenics - u_sutura| / max over nodes |u_sutura|
and both codes' energies per term, and exits 1 when the agreement is worse than --tol.
--save-sutura writes sutura's displacement in the .msh node order (for
`fenics_cap.py --displacement`: FEniCSx's energy at sutura's solution).
"""
import argparse
import json
import os
import sys

import meshio
import numpy as np
from scipy.spatial import cKDTree


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--mesh", required=True)
    ap.add_argument("--sutura", required=True, help="sutura run --out folder")
    ap.add_argument("--fenics", required=True, help="fenics_cap.py --out folder")
    ap.add_argument("--stage", default="gravity")
    ap.add_argument("--tol", type=float, default=1e-6)
    ap.add_argument("--json", help="write the comparison here")
    ap.add_argument("--save-sutura", help="write sutura's displacement here (.npy, one row per .msh node)")
    args = ap.parse_args()

    X = np.asarray(meshio.read(args.mesh).points, dtype=float)
    vtu = meshio.read(os.path.join(args.sutura, args.stage + ".vtu"))
    P = np.asarray(vtu.points, dtype=float)
    Us = np.asarray(vtu.point_data["displacement"], dtype=float)
    dist, idx = cKDTree(X).query(P)
    if dist.max() > 1e-12 or len(np.unique(idx)) != len(P):
        sys.exit("sutura's nodes do not match the .msh nodes (max distance %.3e m)" % dist.max())
    if args.save_sutura:
        U = np.zeros_like(X)
        U[idx] = Us
        np.save(args.save_sutura, U)
    Uf_all = np.load(os.path.join(args.fenics, "fenics_u.npy"))
    Uf = Uf_all[idx]
    scale = np.linalg.norm(Us, axis=1).max()
    diff = np.linalg.norm(Uf - Us, axis=1)
    agreement = diff.max() / scale
    worst = int(np.argmax(diff))

    metrics = json.load(open(os.path.join(args.sutura, "metrics.json")))
    st = metrics["stages"][args.stage]
    es = {t["term"]: t["energy"] for t in st["energy"]["terms"]}
    es["total"] = st["energy"]["total"]
    fen = json.load(open(os.path.join(args.fenics, "fenics.json")))
    ef = fen["energy"]
    print("nodes %d (sutura) of %d (.msh); max |u| sutura %.9e m, fenics %.9e m" %
          (len(P), len(X), scale, np.linalg.norm(Uf, axis=1).max()))
    print("agreement max|u_f - u_s| / max|u_s| = %.3e (worst node at %s, |du| %.3e m); tolerance %.0e" %
          (agreement, np.array2string(P[worst], precision=4), diff[worst], args.tol))
    print("%-13s %22s %22s %10s" % ("energy [J]", "sutura", "fenicsx", "rel.diff"))
    for k in ("NeoHookean", "SkinMembrane", "Gravity", "total"):
        a, b = es.get(k, float("nan")), ef.get(k, float("nan"))
        print("%-13s %22.14e %22.14e %10.2e" % (k, a, b, abs(a - b) / max(abs(a), 1e-300)))
    print("iterations    sutura %d (|R|_inf %.2e N), fenicsx %d (|R|_inf %.2e N)" %
          (st["iterations"], st["residualNorm"], fen["iterations"], fen["residual_inf"]))
    out = {"agreement": agreement, "tolerance": args.tol, "max_u": scale, "energy_sutura": es, "energy_fenics": ef,
           "iterations_sutura": st["iterations"], "iterations_fenics": fen["iterations"],
           "converged_sutura": st["converged"], "converged_fenics": fen["converged"]}
    if args.json:
        json.dump(out, open(args.json, "w"), indent=1)
    sys.exit(0 if agreement <= args.tol else 1)


if __name__ == "__main__":
    main()
