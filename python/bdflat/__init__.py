"""bdflat: bounded-distortion parametrization in the space of metrics [CLW16].

    V, F, TC, FTC = bdflat.read_mesh("mesh.obj")   # or: V, F = bdflat.read_mesh(p)[:2]
    theta = bdflat.read_cones("mesh_Th_hat", V, F)
    r = bdflat.parametrize(V, F, theta)
    bdflat.write_uv_obj("out.obj", V, F, r.uv, r.fuv)

`bdflat.socp.solve` is the SOCP solver with ECOS's calling convention.
"""
import json
import os
from dataclasses import dataclass, field
from typing import Any, Callable, Optional

import numpy as np

from . import _bdflat
from . import socp  # noqa: F401

__version__ = _bdflat.__version__


@dataclass
class Result:
    """One parametrization: status "flat" / "not_flat" / "error", the layout (uv #UV x 2,
    fuv #F x 3, libigl's convention), per-face sigma_a, sigma_b, sqrt_tau, k, the final
    metric (edges #E x 2, edge_length_sq), summary statistics, history, timings and the
    report `bdflat param --report` writes (as a dict)."""

    status: str
    message: str
    uv: np.ndarray
    fuv: np.ndarray
    edges: np.ndarray
    edge_length_sq: np.ndarray
    sigma_a: np.ndarray
    sigma_b: np.ndarray
    sqrt_tau: np.ndarray
    k: np.ndarray
    distortion: dict
    flips: int
    worst_angle_error: float
    num_constrained: int
    num_cones: int
    final_targets: np.ndarray  # theta with free interior vertices at their final angles
    placed_cones: list  # auto_cones: (vertex, placed angle, final angle) per placed cone
    scp_iterations: int
    ipm_iterations: int
    stop_reason: str
    finisher: str
    history: list
    timings: dict
    report: dict = field(repr=False)


def read_mesh(path):
    """(V, F, TC, FTC) of an OBJ / OFF / PLY file, validated as `bdflat param` does; TC and
    FTC are empty without OBJ `vt`. ValueError with the CLI's message on a bad file."""
    return _bdflat.read_mesh(os.fspath(path))


def read_cones(path, V, F, one_based=False, curvature=False, renormalize=False):
    """Per-vertex target angles (radians, NaN = free) from a Th_hat or sparse cone file for
    the mesh (V, F): Gauss-Bonnet is checked, which needs the faces."""
    return _bdflat.read_cones(os.fspath(path), np.asarray(V, dtype=float),
                              np.asarray(F, dtype=np.int32), one_based, curvature, renormalize)


def write_uv_obj(path, V, F, uv, fuv):
    """The CLI's UV OBJ (temporary file + rename)."""
    _bdflat.write_uv_obj(os.fspath(path), np.asarray(V, dtype=float),
                         np.asarray(F, dtype=np.int32), np.asarray(uv, dtype=float),
                         np.asarray(fuv, dtype=np.int32))


def parametrize(V, F, theta=None, variant="v1", max_sigma=None, min_sigma=None, max_k=None,
                threads=0, time_limit=None, max_iterations=None,
                progress: Optional[Callable[[dict], Any]] = None, auto_cones=False,
                cone_sigma=2.0, max_cones=64, cone_quantum=None,
                cone_angles=None, cone_prune=False) -> Result:
    """Bounded-distortion parametrization of (V, F) with per-vertex target angles `theta`
    (radians, NaN = free; None = interior flat, boundary free; a free interior vertex is a
    cone whose angle the optimization chooses, given in `final_targets`). `progress(record)`
    is called after every iteration with the GIL held; returning False stops the run
    (not_flat).
    Ctrl-C raises KeyboardInterrupt at the next iteration. Bad input raises ValueError with
    the CLI's message; a run that fails later returns status "error".
    `auto_cones=True` places cones first, as `bdflat param --auto-cones --cone-sigma
    --max-cones --cone-quantum --cone-angles` (cone_angles "optimized", the default without a
    quantum, or "placed"; cone_prune=True as --cone-prune); `placed_cones` lists them."""
    theta = np.zeros(0) if theta is None else np.asarray(theta, dtype=float)
    quantum = 0.0 if cone_quantum is None else float(cone_quantum)
    d = _bdflat.parametrize(np.asarray(V, dtype=float), np.asarray(F, dtype=np.int32), theta,
                            variant, max_sigma, min_sigma, max_k, threads, time_limit,
                            max_iterations, progress, auto_cones, cone_sigma, max_cones,
                            quantum, cone_angles, bool(cone_prune))
    d["report"] = json.loads(d.pop("report_json"))
    return Result(**d)
