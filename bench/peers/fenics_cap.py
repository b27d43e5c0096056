#!/usr/bin/python3
"""The peer-benchmark cap (bench/peers/README.md) solved by FEniCSx (dolfinx 0.5, Debian's
python3-dolfinx) with Newton and a MUMPS LU factorisation of each Hessian (PETSc).

The SAME discrete problem as bench/peers/cap.xml in sutura, on the same Gmsh tetrahedra:
  - P1 (linear) vector displacement u; position x = X + u;
  - tissue: W = mu/2 (tr F^T F - 3 - 2 ln J) + lambda/2 (J - 1)^2 per rest volume, F = I + grad u,
    J = det F; E = 3000 Pa, nu = 0.45 (mu = E/(2(1+nu)), lambda = E nu/((1+nu)(1-2nu)));
  - skin: on the boundary triangles of Physical Surface "skin", per rest area,
    W_s = mu_s/2 (tr C - 2 - ln det C) + lambda_s/2 (J_s - 1)^2, C the 2x2 right Cauchy-Green
    tensor of the triangle, J_s = sqrt(det C) its area ratio; E = 56e3 Pa, h = 1.55e-3 m,
    nu = 0.5 plane-stress membrane moduli mu_s = E h/(2(1+nu)), lambda_s = E h nu/(1-nu^2).
    For P1 the triangle's affine map is the adjacent tetrahedron's F restricted to the facet's
    tangent plane (F is constant on the tetrahedron), so with N the rest unit normal:
      tr C = tr(F^T F) - |F N|^2       (the in-plane trace: drop the normal direction),
      J_s  = |cof(F) N| = |J F^-T N|   (Nanson: (F t1) x (F t2) = cof(F) (t1 x t2)),
      ln det C = 2 ln J_s;
    With --wrinkling relaxed, W_s is replaced by its tension-field relaxation (taut: W_s;
    wrinkled: W_s at the natural width; slack: 0), as sutura's <SkinMembrane
    wrinkling="relaxed"> (relaxed_membrane below);
  - gravity: - rho a.u per rest volume, rho = 1000 kg/m^3, a = (0, 0, -9.81) m/s^2;
  - the nodes of Physical Surface "base" fixed (u = 0).
F is constant per tetrahedron, so one quadrature point integrates W and W_s exactly; the
gravity term is linear in u and needs degree 1.

Newton from u = 0 (the rest shape): assemble the residual R = dE/du (zero on fixed dofs),
stop when |R|_inf <= --tol (N; sutura's forceTolerance, default 1e-8 N, the same infinity
norm over the free unknowns), else assemble the Hessian, solve H du = -R by MUMPS LU
(KSP preonly + PC lu, factor_solver_type mumps; PETSc keeps the symbolic analysis across
iterations since the pattern does not change), u += s du with s = 1 (plain Newton, what
dolfinx's NewtonSolver does) or, with --linesearch energy, s halved until the energy is
finite and decreases (Armijo 1e-4).

Writes OUT/fenics.json (iterations, energies per term, residuals, phase times) and
OUT/fenics_u.npy (displacement, one row per node of the .msh file in its order, m).
Serial only (one MPI rank); threads: OMP_NUM_THREADS / OPENBLAS_NUM_THREADS (MUMPS, BLAS).

  /usr/bin/python3 bench/peers/fenics_cap.py --mesh cap.msh --out DIR
"""
import time

T_START = time.perf_counter()

import argparse  # noqa: E402
import json  # noqa: E402
import os  # noqa: E402
import sys  # noqa: E402

import numpy as np  # noqa: E402
import meshio  # noqa: E402
import ufl  # noqa: E402
from mpi4py import MPI  # noqa: E402
from petsc4py import PETSc  # noqa: E402
import dolfinx  # noqa: E402
import dolfinx.fem.petsc  # noqa: E402
from dolfinx import fem  # noqa: E402

T_IMPORTS = time.perf_counter()


def lame(E, nu):
    return E / (2 * (1 + nu)), E * nu / ((1 + nu) * (1 - 2 * nu))


def membrane_lame(E, nu, h):
    return E * h / (2 * (1 + nu)), E * h * nu / (1 - nu * nu)


def read_msh(path):
    """Points, tetrahedra and the triangles of each Physical Surface (by name) of a Gmsh file."""
    m = meshio.read(path)
    points = np.asarray(m.points, dtype=np.float64)
    tets = np.asarray(m.cells_dict["tetra"], dtype=np.int64)
    tri = np.asarray(m.cells_dict["triangle"], dtype=np.int64)
    tri_tag = np.asarray(m.cell_data_dict["gmsh:physical"]["triangle"], dtype=np.int32)
    tags = {name: int(v[0]) for name, v in m.field_data.items() if int(v[1]) == 2}
    return points, tets, tri, tri_tag, tags


def relaxed_membrane(Ic, Js, W_taut, mu_s, lmbda_s):
    """The tension-field (Pipkin) relaxation of the membrane energy, as RelaxedSkinMembrane.cpp:
    with the principal stretches l1 <= l2 of C (eigenvalues c1 <= c2 from tr C = Ic and
    det C = Js^2: c2 = (Ic + sqrt(Ic^2 - 4 Js^2))/2, c1 = Js^2/c2),
      taut     (l1 >= nu(l2)):          W(l1, l2)  (W_taut, the membrane energy in Ic, Js),
      wrinkled (l1 < nu(l2), l2 > 1):   W(nu(l2), l2),
      slack    (l2 <= 1):               0,
    nu(l2) the natural width under uniaxial tension l2 (dW/dl1 = 0):
      (mu_s + lambda_s l2^2) nu^2 - lambda_s l2 nu - mu_s = 0, the positive root.
    The derivatives are UFL's of each branch (the conditions are not differentiated)."""
    D = ufl.sqrt(ufl.max_value(Ic * Ic - 4 * Js * Js, 0.0))
    c2 = (Ic + D) / 2
    l2 = ufl.sqrt(c2)
    l1 = Js / l2  # sqrt(c1) = sqrt(Js^2 / c2)
    a = mu_s + lmbda_s * c2
    b = lmbda_s * l2
    nu = (b + ufl.sqrt(b * b + 4 * a * mu_s)) / (2 * a)
    g = nu * l2 - 1
    W_wrinkled = mu_s / 2 * (nu * nu + c2 - 2 - 2 * ufl.ln(nu) - 2 * ufl.ln(l2)) + lmbda_s / 2 * g * g
    return ufl.conditional(ufl.le(l2, 1.0), 0.0, ufl.conditional(ufl.lt(l1, nu), W_wrinkled, W_taut))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--mesh", required=True, help="Gmsh .msh (4.1) of bench/peers/cap.geo")
    ap.add_argument("--out", required=True, help="output folder")
    ap.add_argument("--tol", type=float, default=1e-8, help="|dE/du|_inf tolerance, N (default 1e-8)")
    ap.add_argument("--max-iterations", type=int, default=100)
    ap.add_argument("--linesearch", choices=["none", "energy"], default="none")
    ap.add_argument("--wrinkling", choices=["none", "relaxed"], default="none",
                    help="skin energy: the membrane (none, the paper's) or its tension-field relaxation "
                    "(relaxed: sutura's <SkinMembrane wrinkling=\"relaxed\">)")
    ap.add_argument("--displacement", help="evaluate the energy at this displacement (.npy, msh node "
                    "order) and exit: for checking the energy against sutura's")
    args = ap.parse_args()
    comm = MPI.COMM_WORLD
    if comm.size != 1:
        sys.exit("fenics_cap.py runs on one MPI rank (threads via OMP_NUM_THREADS)")
    os.makedirs(args.out, exist_ok=True)
    phases = {"imports": T_IMPORTS - T_START}

    # ---- mesh -------------------------------------------------------------------------------
    t = time.perf_counter()
    points, tets, tri, tri_tag, tags = read_msh(args.mesh)
    domain = ufl.Mesh(ufl.VectorElement("Lagrange", ufl.tetrahedron, 1))
    mesh = dolfinx.mesh.create_mesh(comm, tets, points, domain)
    tdim = mesh.topology.dim
    ents, vals = dolfinx.cpp.io.distribute_entity_data(mesh._mesh, tdim - 1, tri, tri_tag)
    mesh.topology.create_connectivity(tdim - 1, tdim)
    facet_tags = dolfinx.mesh.meshtags_from_entities(mesh, tdim - 1, dolfinx.cpp.graph.AdjacencyList_int32(ents),
                                                     vals.astype(np.int32))
    skin, base = tags["skin"], tags["base"]
    n_skin = int(np.count_nonzero(facet_tags.values == skin))
    if n_skin != int(np.count_nonzero(tri_tag == skin)):
        sys.exit("skin facets lost when tagging the dolfinx mesh")
    phases["mesh"] = time.perf_counter() - t

    # ---- forms ------------------------------------------------------------------------------
    t = time.perf_counter()
    V = fem.VectorFunctionSpace(mesh, ("Lagrange", 1))
    u = fem.Function(V)
    v = ufl.TestFunction(V)
    du = ufl.TrialFunction(V)
    mu, lmbda = lame(3000.0, 0.45)
    mu_s, lmbda_s = membrane_lame(56e3, 0.5, 1.55e-3)
    rho, accel = 1000.0, (0.0, 0.0, -9.81)

    F = ufl.Identity(3) + ufl.grad(u)
    J = ufl.det(F)
    trFF = ufl.tr(F.T * F)
    W = mu / 2 * (trFF - 3 - 2 * ufl.ln(J)) + lmbda / 2 * (J - 1) ** 2
    N = ufl.FacetNormal(mesh)  # rest (reference) unit normal: the mesh is the rest shape
    FN = F * N
    cofN = ufl.cofac(F) * N  # cof(F) = J F^-T (UFL's Cofactor is the true cofactor matrix)
    Js = ufl.sqrt(ufl.dot(cofN, cofN))
    Ic = trFF - ufl.dot(FN, FN)  # tr C, C the 2x2 right Cauchy-Green tensor of the facet
    Ws = mu_s / 2 * (Ic - 2 - 2 * ufl.ln(Js)) + lmbda_s / 2 * (Js - 1) ** 2
    if args.wrinkling == "relaxed":
        Ws = relaxed_membrane(Ic, Js, Ws, mu_s, lmbda_s)
    b = ufl.as_vector([rho * a for a in accel])
    dx0 = ufl.Measure("dx", domain=mesh, metadata={"quadrature_degree": 0})
    dx1 = ufl.Measure("dx", domain=mesh, metadata={"quadrature_degree": 1})
    ds0 = ufl.Measure("ds", domain=mesh, subdomain_data=facet_tags, metadata={"quadrature_degree": 0})
    energy_terms = {"NeoHookean": W * dx0, "SkinMembrane": Ws * ds0(skin), "Gravity": -ufl.dot(b, u) * dx1}
    Pi = sum(energy_terms.values())
    R = ufl.derivative(Pi, u, v)
    H = ufl.derivative(R, u, du)
    energy_forms = {k: fem.form(e) for k, e in energy_terms.items()}
    R_form, H_form = fem.form(R), fem.form(H)
    base_facets = facet_tags.indices[facet_tags.values == base]
    bc = fem.dirichletbc(np.zeros(3, dtype=PETSc.ScalarType),
                         fem.locate_dofs_topological(V, tdim - 1, base_facets), V)
    phases["forms"] = time.perf_counter() - t

    # dof -> .msh node (P1: one dof block per vertex; geometry node -> input row of `points`)
    cells_dofs = V.dofmap.list.array.reshape(-1, 4)
    cells_geom = mesh.geometry.dofmap.array.reshape(-1, 4)
    node_of_dof = np.empty(V.dofmap.index_map.size_local, dtype=np.int64)
    node_of_dof[cells_dofs.ravel()] = np.asarray(mesh.geometry.input_global_indices)[cells_geom.ravel()]
    if np.abs(V.tabulate_dof_coordinates() - points[node_of_dof]).max() > 1e-12:
        sys.exit("dof to msh node map is wrong")

    def energies():
        return {k: comm.allreduce(fem.assemble_scalar(f), op=MPI.SUM) for k, f in energy_forms.items()}

    timing = {"residual": 0.0, "hessian": 0.0, "factor_solve": 0.0, "energy": 0.0}

    if args.displacement:
        U = np.load(args.displacement)
        u.x.array[:] = U[node_of_dof].ravel()
        e = energies()
        json.dump({"energy": dict(e, total=sum(e.values()))}, open(os.path.join(args.out, "fenics_energy.json"), "w"),
                  indent=1)
        print(json.dumps(e))
        return

    # ---- Newton -----------------------------------------------------------------------------
    t_solve = time.perf_counter()
    A = fem.petsc.create_matrix(H_form)
    r = fem.petsc.create_vector(R_form)
    dx_vec = A.createVecRight()
    ksp = PETSc.KSP().create(comm)
    ksp.setType("preonly")
    ksp.getPC().setType("lu")
    ksp.getPC().setFactorSolverType("mumps")
    ksp.setOperators(A)

    def residual():
        t0 = time.perf_counter()
        with r.localForm() as rl:
            rl.set(0.0)
        fem.petsc.assemble_vector(r, R_form)
        r.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
        fem.petsc.set_bc(r, [bc], u.vector, -1.0)  # zero on the fixed dofs (u = 0 there)
        timing["residual"] += time.perf_counter() - t0
        return r.norm(PETSc.NormType.NORM_INFINITY)

    def total_energy():
        t0 = time.perf_counter()
        e = sum(energies().values())
        timing["energy"] += time.perf_counter() - t0
        return e

    log = []
    res = residual()
    res0 = res
    it, converged = 0, res <= args.tol
    E_cur = total_energy() if args.linesearch == "energy" else None
    while not converged and it < args.max_iterations:
        t0 = time.perf_counter()
        A.zeroEntries()
        fem.petsc.assemble_matrix(A, H_form, bcs=[bc])
        A.assemble()
        timing["hessian"] += time.perf_counter() - t0
        t0 = time.perf_counter()
        ksp.setOperators(A)
        ksp.solve(r, dx_vec)  # H du = R; the step is -du
        timing["factor_solve"] += time.perf_counter() - t0
        if ksp.getConvergedReason() < 0:
            sys.exit("MUMPS failed: KSP reason %d" % ksp.getConvergedReason())
        step = 1.0
        u0 = u.x.array.copy()
        d = dx_vec.array_r.copy()
        if args.linesearch == "energy":
            slope = -float(np.dot(r.array_r, d))
            if slope > 0:  # H indefinite: -du goes uphill, so go along +du (downhill)
                d, slope = -d, -slope
            while True:
                u.x.array[:] = u0 - step * d
                E_new = total_energy()
                if np.isfinite(E_new) and E_new <= E_cur + 1e-4 * step * slope:
                    break
                step *= 0.5
                if step < 1e-10:
                    sys.exit("line search failed")
            E_cur = E_new
        else:
            u.x.array[:] = u0 - d
        it += 1
        res = residual()
        log.append({"iteration": it, "residual_inf": res, "step": step, "max_du": float(np.abs(step * d).max())})
        print("newton %2d  |R|_inf %.3e N  step %.3g" % (it, res, step), flush=True)
        if not np.isfinite(res) or res > 1e6 * res0:
            print("diverged", flush=True)
            break
        converged = res <= args.tol
    phases["newton"] = time.perf_counter() - t_solve
    phases.update({"newton_" + k: v for k, v in timing.items()})

    # ---- results ----------------------------------------------------------------------------
    t = time.perf_counter()
    e = energies()
    U = np.zeros_like(points)
    U[node_of_dof] = u.x.array.reshape(-1, 3)[: len(node_of_dof)]
    np.save(os.path.join(args.out, "fenics_u.npy"), U)
    residual_2 = r.norm(PETSc.NormType.NORM_2)
    phases["results"] = time.perf_counter() - t
    phases["total_in_python"] = time.perf_counter() - T_START
    out = {
        "code": "FEniCSx dolfinx %s, PETSc %s, MUMPS LU" % (dolfinx.__version__,
                                                             ".".join(map(str, PETSc.Sys.getVersion()))),
        "mesh": os.path.abspath(args.mesh),
        "nodes": int(len(points)), "tetrahedra": int(len(tets)), "skin_triangles": n_skin,
        "converged": bool(converged), "iterations": it, "tolerance_inf": args.tol,
        "residual_inf": res, "residual_2": residual_2,
        "linesearch": args.linesearch,
        "wrinkling": args.wrinkling,
        "energy": dict(e, total=sum(e.values())),
        "max_displacement": float(np.linalg.norm(U, axis=1).max()),
        "seconds": phases,
        "threads": {k: os.environ.get(k) for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS")},
        "log": log,
    }
    json.dump(out, open(os.path.join(args.out, "fenics.json"), "w"), indent=1)
    print("converged %s in %d Newton iterations, |R|_inf %.2e N, energy %.9e J, max |u| %.6e m, %.2f s" %
          (converged, it, res, out["energy"]["total"], out["max_displacement"], phases["total_in_python"]))
    sys.exit(0 if converged else 3)


if __name__ == "__main__":
    main()
