"""bdflat's SOCP solver with ECOS's calling convention, so code written for `ecos.solve`
switches by changing its import:

    sol = bdflat.socp.solve(c, G, h, dims, A=None, b=None, P=None, verbose=False, ...)

solves  min 1/2 x'Px + c'x  s.t.  Gx + s = h, s in R+^l x Q^q1 x ..., Ax = b  (P is an
extension, as in Clarabel; its upper triangle is used). G, A, P: scipy.sparse (any format,
converted to CSC) or dense arrays; dims = {"l": int, "q": [sizes]}. The result has ECOS's
keys x, y, s, z and info {exitFlag, infostring, pcost, dcost, pres, dres, gap, relgap, iter,
timing {runtime, tsetup, tsolve}}.

Exit flags (EXIT_FLAGS below): 0 optimal, 10 close to optimal (reduced accuracy), 1 primal
infeasible (y, z certificate with h'z + b'y = -1; x, s NaN), 2 dual infeasible (x, s with
c'x = -1; y, z NaN), -1 iteration or time limit, -2 numerical problems or no progress.
Ctrl-C raises KeyboardInterrupt (where ECOS returns -4).
"""
import numpy as np
import scipy.sparse as sp

from . import _bdflat

# bdflat status -> (ECOS exitFlag, ECOS infostring)
EXIT_FLAGS = {
    "solved": (0, "Optimal solution found"),
    "almost_solved": (10, "Close to optimal solution found"),
    "primal_infeasible": (1, "Primal infeasible"),
    "dual_infeasible": (2, "Dual infeasible"),
    "max_iterations": (-1, "Maximum number of iterations reached"),
    "max_time": (-1, "Time limit reached"),
    "numerical_error": (-2, "Numerical problems (unreliable search direction)"),
    "insufficient_progress": (-2, "Numerical problems (no progress)"),
}


def _csc(M, rows, cols, name):
    if M is None:
        M = sp.csc_matrix((rows, cols))
    elif not sp.issparse(M):
        M = sp.csc_matrix(np.atleast_2d(np.asarray(M, dtype=float)))
    M = sp.csc_matrix(M, dtype=float)
    if M.shape != (rows, cols):
        raise ValueError(f"{name} must be {rows} x {cols} (got {M.shape[0]} x {M.shape[1]})")
    M.sum_duplicates()
    M.sort_indices()
    return (rows, cols, M.indptr.astype(np.int32), M.indices.astype(np.int32), M.data)


def solve(c, G, h, dims, A=None, b=None, P=None, verbose=False, feastol=1e-8, abstol=1e-8,
          reltol=1e-8, feastol_inacc=1e-4, abstol_inacc=5e-5, reltol_inacc=5e-5, max_iters=100,
          threads=0):
    c = np.asarray(c, dtype=float).ravel()
    n = c.size
    h = np.zeros(0) if h is None else np.asarray(h, dtype=float).ravel()
    m = h.size
    b = np.zeros(0) if b is None else np.asarray(b, dtype=float).ravel()
    p = b.size
    if (A is None) != (p == 0):
        raise ValueError("A and b must be given together")
    if "e" in dims and dims["e"]:
        raise ValueError("exponential cones (dims['e']) are not supported")
    l = int(dims.get("l", 0))
    q = [int(s) for s in dims.get("q", [])]
    if l + sum(q) != m:
        raise ValueError(f"dims: l + sum(q) = {l + sum(q)} but h has {m} rows")
    if P is not None:
        P = sp.triu(sp.csc_matrix(P, dtype=float), format="csc")
    settings = {"tol_feas": feastol, "tol_gap_abs": abstol, "tol_gap_rel": reltol,
                "reduced_tol_feas": feastol_inacc, "reduced_tol_gap_abs": abstol_inacc,
                "reduced_tol_gap_rel": reltol_inacc, "max_iter": int(max_iters),
                "verbosity": 1 if verbose else 0, "num_threads": int(threads)}
    r = _bdflat._socp_solve(_csc(P, n, n, "P"), c, _csc(G, m, n, "G"), h, l, q,
                            _csc(A, p, n, "A"), b, settings)
    flag, info_string = EXIT_FLAGS[r["status"]]
    x, s, y, z = r["x"], r["s"], r["y"], r["z"]
    pcost, dcost = r["pcost"], r["dcost"]
    nan = np.nan
    if flag == 1:  # certificate normalized as ECOS does: h'z + b'y = -1
        scale = -1.0 / (h @ z + b @ y)
        y, z = y * scale, z * scale
        x, s = np.full(n, nan), np.full(m, nan)
        pcost, dcost = nan, nan
    elif flag == 2:  # c'x = -1
        scale = -1.0 / (c @ x)
        x, s = x * scale, s * scale
        y, z = np.full(p, nan), np.full(m, nan)
        pcost, dcost = nan, nan
    gap = r["gap"]
    info = {"exitFlag": flag, "infostring": info_string, "pcost": pcost, "dcost": dcost,
            "pres": r["pres"], "dres": r["dres"], "gap": gap,
            "relgap": gap / max(1e-300, min(abs(pcost), abs(dcost))) if flag in (0, 10) else nan,
            "iter": r["iter"], "status": r["status"], "message": r["message"],
            "timing": {"runtime": r["total_s"], "tsetup": r["setup_s"],
                       "tsolve": r["total_s"] - r["setup_s"]}}
    return {"x": x, "y": y, "s": s, "z": z, "info": info}
