"""An MX NLP whose nonlinear rows and cost are calls of small SX Functions on inputs linear in x,
each Function's derivatives built once per process and the NLP's assembled by the chain rule.

In the paper transcription every row at a time point is a function of q, q̇, q̈ (and τ) there,
and those are linear maps of the spline's control points: w = A(p) x + b(p). A call's outputs
stand in the NLP's f and g as symbols Y, and f, g are affine in (x, Y) with coefficients that
depend on the parameters only (checked), so with L = λ_f f + λ_gᵀ g

    jac g = ∂g/∂x + ∂g/∂Y · J_F(w) A,    ∇²L = Σ_calls Aᵀ ∇²_w(μ·F)(w) A,    μ = ∂L/∂Y.

Each call sees only the variables x_loc that its w depends on (A restricted to them). The calls
of one Function whose A has one sparsity pattern are one mapped SX call (`Function.map`) giving
their Jacobian and Hessian nonzeros in x_loc, added into the NLP's by a constant sparse matrix
(as transcription/mapped.py does for the collocation stages). nlpsol's own Hessian of the
written-out NLP colours all of x at once: about three times the operations per evaluation, and
seconds of symbolic work per build.
"""

from __future__ import annotations

import hashlib

import casadi as ca
import numpy as np

from liftsim.transcription import native
from liftsim.transcription.mapped import assemble

_BUILT: dict[tuple, dict] = {}


def _pattern_key(sp: ca.Sparsity) -> tuple:
    return sp.size1(), sp.size2(), tuple(sp.colind()), tuple(sp.row())


def _group_functions(fn: ca.Function, local: tuple[int, ...], sp_a: ca.Sparsity) -> dict:
    """value, Jacobian nonzeros and Lagrangian-Hessian nonzeros (upper triangle) of `fn` as
    functions of (x_loc, a, b, the other inputs[, μ]) with w = A x_loc + b, A = Sparsity sp_a
    with nonzeros a; built once per process, compiled to C where a library of them is cached
    (transcription/native.py; compiled in the background the first time, so that no solve waits
    for the compiler)."""
    key = (id(fn), local, _pattern_key(sp_a))
    if key in _BUILT:
        return _BUILT[key]
    ins = fn.sx_in()
    w = ca.vertcat(*[ins[i] for i in local])
    y = ca.vertcat(*fn.call(ins))
    mu = ca.SX.sym("mu", y.shape[0])
    x_loc, a, b = ca.SX.sym("x_loc", sp_a.size2()), ca.SX.sym("a", sp_a.nnz()), ca.SX.sym("b", w.shape[0])
    A = ca.SX(sp_a, a)
    J = ca.mtimes(ca.jacobian(y, w), A)
    H = ca.triu(ca.mtimes([A.T, ca.hessian(ca.dot(mu, y), w)[0], A]))
    y, J, H = ca.substitute([y, J, H], [w], [ca.mtimes(A, x_loc) + b])
    base = [x_loc, a, b] + [ins[i] for i in range(fn.n_in()) if i not in local]
    # named by what they are, not by build order, so every process finds the same library
    n = f"{fn.name()}_{hashlib.sha256(repr((local, key[2])).encode()).hexdigest()[:8]}"
    fns = {"value": ca.Function(f"{n}_value", base, [y]), "jac": ca.Function(f"{n}_jac", base, [J.nz[:]]),
           "hess": ca.Function(f"{n}_hess", base + [mu], [H.nz[:]])}
    # the NLP's gradient of f differentiates the cost calls' values once (reverse mode)
    out = {**native.compiled(n, fns, differentiable=("value",), background=True),
           "jac_sp": J.sparsity(), "hess_sp": H.sparsity(), "fn": fn}
    _BUILT[key] = out
    return out


class LocalCalls:
    """Collects the calls of an NLP on MX symbols x; `nlp` writes them out (see the module doc)."""

    def __init__(self, x: ca.MX):
        self.x = x
        self.calls: list[dict] = []

    def __call__(self, fn: ca.Function, **kwargs) -> dict[str, ca.MX]:
        """fn(**kwargs) as {output name: symbol standing for it} (column outputs)."""
        args = [ca.MX(kwargs[n]) for n in fn.name_in()]
        k = len(self.calls)
        Y = {n: ca.MX.sym(f"{fn.name()}{k}_{n}", fn.sparsity_out(n)) if fn.numel_out(n) else ca.MX(0, 1)
             for n in fn.name_out()}
        local = tuple(i for i, v in enumerate(args) if ca.depends_on(v, self.x))
        self.calls.append({"fn": fn, "args": args, "local": local,
                           "Y": [Y[n] for n in fn.name_out() if fn.numel_out(n)]})
        return Y

    def _linear_maps(self):
        """Per call: the variables its inputs depend on (idx), the pattern of A restricted to
        them, and where A's nonzeros and b sit in those of every call's w = A x + b stacked;
        returns (∂w/∂x of all calls, b of all calls) as MX of the parameters."""
        W = ca.vertcat(*[a for c in self.calls for a in (c["args"][i] for i in c["local"])])
        A = ca.jacobian(W, self.x)
        if ca.depends_on(A, self.x):
            raise ValueError("the inputs of the local calls must be linear in x")
        rows, cols = (np.asarray(v, dtype=int) for v in A.sparsity().get_triplet())  # nonzero order
        start = 0
        for c in self.calls:
            m = sum(c["args"][i].numel() for i in c["local"])
            nz = np.flatnonzero((rows >= start) & (rows < start + m))  # column-major within the call
            c["idx"], local_col = np.unique(cols[nz], return_inverse=True)
            c["sp_a"] = ca.Sparsity.triplet(m, len(c["idx"]), (rows[nz] - start).tolist(), local_col.tolist())
            c["a_nz"], c["b_rows"] = nz, np.arange(start, start + m)
            start += m
        return A.nz[:], ca.substitute(W, self.x, ca.MX.zeros(self.x.shape))

    def _groups(self) -> dict[tuple, list[int]]:
        groups: dict[tuple, list[int]] = {}
        for k, c in enumerate(self.calls):
            groups.setdefault((id(c["fn"]), c["local"], _pattern_key(c["sp_a"])), []).append(k)
        return groups

    def nlp(self, f, g, p) -> tuple[ca.MX, ca.MX, dict]:
        """(f, g) with the calls' values in place of their symbols, and nlpsol's options grad_f,
        jac_g, hess_lag for them (parameters p)."""
        x, nx, ng = self.x, self.x.shape[0], g.shape[0]
        Y = ca.vertcat(*[s for c in self.calls for s in c["Y"]])
        D = ca.jacobian(ca.vertcat(f, g), ca.vertcat(x, Y))
        if ca.depends_on(D, ca.vertcat(x, Y)):
            raise ValueError("f and g must be affine in x and in the outputs of the local calls")
        offset = np.cumsum([0] + [sum(s.shape[0] for s in c["Y"]) for c in self.calls])
        a_all, b_all = self._linear_maps()
        groups = self._groups()
        # everything that depends on the parameters only, in one SX call per evaluation
        per_p = [D]
        for ks in groups.values():
            cs = [self.calls[k] for k in ks]
            for part, whole in (("a_nz", a_all), ("b_rows", b_all)):
                rows = np.concatenate([c[part] for c in cs]).tolist()
                per_p.append(ca.reshape(whole[rows], len(cs[0][part]), len(cs)))
        per_p = ca.Function("local_p_terms", [p], per_p).expand()(p)
        D, per_p = per_p[0], per_p[1:]
        Jd, gY, fY = D[1:, :nx], D[1:, nx:], D[0, nx:]
        lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", ng)
        mu = ca.mtimes(gY.T, lam_g) + fY.T * lam_f
        values = [None] * len(self.calls)
        jac = ([], [], [])  # nonzeros, rows (in Y), columns
        hess = ([], [], [])
        for (ks, (a, b)) in zip(groups.values(), zip(per_p[0::2], per_p[1::2])):
            c0 = self.calls[ks[0]]
            fns = _group_functions(c0["fn"], c0["local"], c0["sp_a"])
            n = len(ks)
            idx = np.stack([self.calls[k]["idx"] for k in ks], axis=1)  # (n_loc, n)
            X = ca.reshape(x[idx.ravel(order="F").tolist()], idx.shape[0], n)
            other = [i for i in range(c0["fn"].n_in()) if i not in c0["local"]]
            same = [j for j, i in enumerate(other)
                    if all(ca.is_equal(self.calls[k]["args"][i], c0["args"][i], 2) for k in ks)]
            O = [c0["args"][i] if j in same else ca.horzcat(*[self.calls[k]["args"][i] for k in ks])
                 for j, i in enumerate(other)]
            fixed = [3 + j for j in same]  # inputs shared by every instance
            V = fns["value"].map(f"{fns['value'].name()}_{n}", "serial", n, fixed, [])(X, a, b, *O)
            for j, k in enumerate(ks):
                values[k] = V[:, j]
            m = fns["value"].size1_out(0)
            rows_y = offset[ks][None, :] + np.arange(m)[:, None]  # (m, n) row in Y of each output
            MU = ca.reshape(mu[rows_y.ravel(order="F").tolist()], m, n)
            jr, jc = (np.asarray(v, dtype=int) for v in fns["jac_sp"].get_triplet())
            jac[0].append(ca.vec(fns["jac"].map(f"{fns['jac'].name()}_{n}", "serial", n, fixed, [])(X, a, b, *O)))
            jac[1].append(rows_y[jr].ravel(order="F"))
            jac[2].append(idx[jc].ravel(order="F"))
            hr, hc = (np.asarray(v, dtype=int) for v in fns["hess_sp"].get_triplet())
            H = fns["hess"].map(f"{fns['hess'].name()}_{n}", "serial", n, fixed, [])(X, a, b, *O, MU)
            hess[0].append(ca.vec(H))
            hess[1].append(idx[hr].ravel(order="F"))
            hess[2].append(idx[hc].ravel(order="F"))
        symbols, defs = [], []
        for c, v in zip(self.calls, values):
            sizes = np.cumsum([0] + [s.shape[0] for s in c["Y"]])
            symbols += c["Y"]
            defs += [v[int(lo):int(hi)] for lo, hi in zip(sizes[:-1], sizes[1:])]
        f_x, g_x = ca.substitute([f, g], symbols, defs)
        nz = ca.vertcat(*jac[0])
        JY = assemble(Y.shape[0], nx, np.concatenate(jac[1]), np.concatenate(jac[2]), nz, nz.shape[0], None)
        J = Jd + ca.mtimes(gY, JY)
        nz = ca.vertcat(*hess[0])
        H = assemble(nx, nx, np.concatenate(hess[1]), np.concatenate(hess[2]), nz, nz.shape[0], None)
        return f_x, g_x, {
            "grad_f": ca.Function("nlp_grad_f", [x, p], [f_x, ca.gradient(f_x, x)], ["x", "p"], ["f", "grad_f_x"]),
            "jac_g": ca.Function("nlp_jac_g", [x, p], [g_x, J], ["x", "p"], ["g", "jac_g_x"]),
            "hess_lag": ca.Function("nlp_hess_l", [x, p, lam_f, lam_g], [H],
                                    ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"])}
