"""An NLP assembled from stages mapped over a grid, with each stage's derivatives built once.

A stage is one kind of time point or interval (a collocation node, an interval, the two ends):
its constraint rows and its share of the objective as functions of its own few variables w.
Each stage is a CasADi Function, and so are its Jacobian and its Lagrangian Hessian (both in SX,
so they keep every structural zero), built once per process and mapped over the stage's
instances (`Function.map`). The NLP's Jacobian and upper-triangular Hessian are then gathered
from the mapped nonzeros by one constant sparse matrix (entries of neighbouring stages that
share a variable are summed), and handed to `nlpsol` as its `jac_g`, `grad_f` and `hess_lag`.
So a grid of any size costs the same symbolic work; only index arrays grow with it. Where a C
compiler is found, the stage Functions are compiled once per machine (transcription/native.py).

Why not let nlpsol differentiate the mapped MX graph: its Hessian is then found by one
forward-over-reverse sweep per colour (tens of sweeps over the whole grid per iteration),
about ten times the cost of evaluating these per-stage Hessians.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import casadi as ca
import numpy as np

from liftsim.problem import constraints as con
from liftsim.transcription import native


@dataclass(frozen=True)
class Stage:
    """`rows(w, P, c)` → {block name: SX column}, `cost(w, P, c)` → SX scalar (or None); w has
    n_w local variables, c holds n_c numbers per instance (grid spacing, quadrature weight)."""

    name: str
    n_w: int
    n_c: int
    blocks: tuple[str, ...]
    rows: Callable
    cost: Callable | None = None


_BUILT: dict[tuple, dict] = {}


def stage_functions(stage: Stage) -> dict:
    """rows, cost, Jacobian nonzeros and Lagrangian-Hessian nonzeros of a stage, once per process
    (compiled where a C compiler is found: transcription/native.py)."""
    key = (stage.name, stage.blocks)
    if key in _BUILT:
        return _BUILT[key]
    w, P, c = ca.SX.sym("w", stage.n_w), ca.SX.sym("P", con.N_PARAMS), ca.SX.sym("c", stage.n_c)
    rows = stage.rows(w, P, c)
    r = [rows[b] for b in stage.blocks]
    r_all = ca.vertcat(*r)
    cost = stage.cost(w, P, c) if stage.cost is not None else ca.SX(0)
    sigma, lam = ca.SX.sym("sigma"), ca.SX.sym("lam", r_all.shape[0])
    J = ca.jacobian(r_all, w)
    H = ca.hessian(sigma * cost + ca.dot(lam, r_all), w)[0]
    n = stage.name
    fns = {"rows": ca.Function(f"{n}_rows", [w, P, c], r),
           "cost": ca.Function(f"{n}_cost", [w, P, c], [cost]),
           "grad": ca.Function(f"{n}_grad", [w, P, c], [ca.densify(ca.gradient(cost, w))]),
           "jac": ca.Function(f"{n}_jac", [w, P, c], [J.nz[:]]),
           "hess": ca.Function(f"{n}_hess", [w, P, c, sigma, lam], [H.nz[:]])}
    # compiled (transcription/native.py); nlpsol differentiates the NLP's f and g once, in reverse
    # mode, for its multiplier of p: the adjoints of rows and cost are compiled with them
    out = {**native.compiled(n, fns, differentiable=("rows", "cost")),
           "jac_sp": J.sparsity(), "hess_sp": H.sparsity(),
           "row_block": np.concatenate([np.full(x.shape[0], i) for i, x in enumerate(r)]).astype(int),
           "row_in_block": np.concatenate([np.arange(x.shape[0]) for x in r]).astype(int),
           "block_rows": [x.shape[0] for x in r]}
    _BUILT[key] = out
    return out


def _gather(n_out: int, dest: np.ndarray) -> ca.DM:
    """The constant 0/1 matrix that adds source nonzero j into destination dest[j] (one entry per
    column, so its compressed-column form is written down directly)."""
    return ca.DM(ca.Sparsity(n_out, len(dest), np.arange(len(dest) + 1).tolist(), np.asarray(dest).tolist()), 1.0)


def _pattern(n_row: int, n_col: int, rows: np.ndarray, cols: np.ndarray) -> tuple[ca.Sparsity, np.ndarray]:
    """The sparsity of entries (rows[k], cols[k]) (duplicates merged) and the nonzero of each k."""
    uniq, mapping = np.unique(cols.astype(np.int64) * n_row + rows, return_inverse=True)  # column-major order
    col = uniq // n_row
    colind = np.searchsorted(col, np.arange(n_col + 1))
    return ca.Sparsity(n_row, n_col, colind.tolist(), (uniq % n_row).tolist()), mapping


class MappedNLP:
    """The rows and cost of `instances` = [(stage, idx (n_w, n) global indices into x, consts
    (n_c, n))], on symbols x, P (MX)."""

    def __init__(self, x: ca.MX, P: ca.MX, instances: list[tuple[Stage, np.ndarray, np.ndarray]]):
        self.x, self.P = x, P
        self.parts = []
        self.blocks: dict[str, ca.MX] = {}
        cost = 0
        for stage, idx, consts in instances:
            fns = stage_functions(stage)
            n = idx.shape[1]
            W = ca.reshape(x[idx.ravel(order="F").tolist()], stage.n_w, n)
            C = ca.DM(np.asarray(consts, dtype=float).reshape(stage.n_c, n))
            rows = fns["rows"].map(f"{stage.name}_rows_{n}", "serial", n, [1], [])(W, P, C)
            rows = rows if isinstance(rows, (list, tuple)) else [rows]
            for b, m in zip(stage.blocks, rows):
                self.blocks[b] = m
            if stage.cost is not None:
                cost = cost + ca.sum2(fns["cost"].map(f"{stage.name}_cost_{n}", "serial", n, [1], [])(W, P, C))
            self.parts.append((stage, fns, idx, W, C, n))
        self.f = cost

    def derivative_options(self, g: ca.MX, slices: dict[str, slice]) -> dict:
        """nlpsol options grad_f, jac_g, hess_lag for the constraint vector g of these blocks, laid
        out as `slices` (common.Constraints: g() and slices())."""
        x, P = self.x, self.P
        nx, ng = x.shape[0], g.shape[0]
        lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", ng)
        jac_nz, jac_r, jac_c, hess_nz, hess_r, hess_c, grad_nz, grad_r = [], [], [], [], [], [], [], []
        base_j = base_h = base_g = 0
        for stage, fns, idx, W, C, n in self.parts:
            # global row of each local row of each instance (instance-major within a block)
            block = fns["row_block"]
            start = np.array([slices[b].start for b in stage.blocks])[block]
            size = np.array(fns["block_rows"])[block]
            g_row = (start + fns["row_in_block"])[:, None] + size[:, None] * np.arange(n)[None, :]  # (m_all, n)
            lam = ca.reshape(lam_g[g_row.ravel(order="F").tolist()], g_row.shape[0], n)
            lr, lc = fns["jac_sp"].get_triplet()
            nnz = len(lr)
            jac_nz.append(ca.vec(fns["jac"].map(f"{stage.name}_jac_{n}", "serial", n, [1], [])(W, P, C)))
            jac_r.append(g_row[np.asarray(lr, dtype=int)].ravel(order="F"))
            jac_c.append(idx[np.asarray(lc, dtype=int)].ravel(order="F"))
            base_j += nnz * n
            hr, hc = (np.asarray(v, dtype=int) for v in fns["hess_sp"].get_triplet())
            H = fns["hess"].map(f"{stage.name}_hess_{n}", "serial", n, [1, 3], [])(W, P, C, lam_f, lam)
            gr, gc = idx[hr], idx[hc]  # (nnz, n) global row and column of each local nonzero
            keep = (gr <= gc).ravel(order="F")  # the upper triangle only (Ipopt's triu Hessian)
            hess_nz.append((ca.vec(H), keep, base_h))
            hess_r.append(gr.ravel(order="F")[keep])
            hess_c.append(gc.ravel(order="F")[keep])
            base_h += len(hr) * n
            if stage.cost is not None:
                grad_nz.append(ca.vec(fns["grad"].map(f"{stage.name}_grad_{n}", "serial", n, [1], [])(W, P, C)))
                grad_r.append(idx.ravel(order="F"))
                base_g += stage.n_w * n
        jac = assemble(ng, nx, np.concatenate(jac_r), np.concatenate(jac_c), ca.vertcat(*jac_nz), base_j, None)
        src = np.concatenate([np.flatnonzero(k) + b for _, k, b in hess_nz])
        hess = assemble(nx, nx, np.concatenate(hess_r), np.concatenate(hess_c), ca.vertcat(*[h for h, _, _ in hess_nz]),
                         base_h, src)
        grad = ca.densify(ca.mtimes(_gather(nx, np.concatenate(grad_r)), ca.vertcat(*grad_nz)))
        return {"grad_f": ca.Function("nlp_grad_f", [x, P], [self.f, grad], ["x", "p"], ["f", "grad_f_x"]),
                "jac_g": ca.Function("nlp_jac_g", [x, P], [g, jac], ["x", "p"], ["g", "jac_g_x"]),
                "hess_lag": ca.Function("nlp_hess_l", [x, P, lam_f, lam_g], [hess],
                                        ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"])}


def assemble(n_row: int, n_col: int, rows: np.ndarray, cols: np.ndarray, nz: ca.MX, n_src: int,
              src: np.ndarray | None) -> ca.MX:
    """The sparse matrix whose entries (rows[k], cols[k]) sum the source nonzeros nz[src[k]]
    (src: all n_src of them, in order, when None)."""
    sp, mapping = _pattern(n_row, n_col, rows, cols)
    if src is not None:  # sources not kept (the Hessian's lower triangle) add nowhere: drop them first
        nz = nz[src.tolist()]
    return ca.MX(sp, ca.mtimes(_gather(sp.nnz(), mapping), nz))
