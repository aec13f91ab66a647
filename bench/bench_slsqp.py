"""Ipopt vs scipy SLSQP on the seed's 75-variable paper-mode NLP (docs/engine.md, "Speed").

Both solvers get the SAME problem: the NLP that liftsim.transcription.paper builds (its nlpsol
oracle gives f(x, p) and g(x, p)), the same parameter vector P (seed task, seed body, the
ankle_torque objective's weights), the same bounds and the same deterministic initial guess.
SLSQP gets exact derivatives: CasADi Functions for f, ∇f, g and ∂g/∂x (what a Python user
would write instead of the seed's MATLAB fmincon).

Timing: Ipopt is built once (build excluded) and called warm (same compiled solver), from the
initial guess each run; SLSQP likewise from the initial guess. Medians over --runs runs.
Targets (docs/engine.md, "Speed"): Ipopt ≤ 0.1 s median and ≥ 40× faster than SLSQP.

    .venv/bin/python bench/bench_slsqp.py [--runs 7] [--slsqp-runs 3]
"""

from __future__ import annotations

import os

# One BLAS thread for both solvers: on this shared 2-core machine OpenBLAS's threads on tiny
# matrices oversubscribe the cores and made SLSQP's QP 30x slower and erratic (54–66 s vs 1.2 s).
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402

import casadi as ca  # noqa: E402
import numpy as np  # noqa: E402
from scipy.optimize import minimize  # noqa: E402

from liftsim.problem.resolved import resolve  # noqa: E402
from liftsim.problem.task import SEED_PRESET_TASK  # noqa: E402
from liftsim.transcription import paper  # noqa: E402
import figures  # noqa: E402  (bench/, the script's own directory)


def _problem():
    t0 = time.perf_counter()
    built = paper.Paper()
    build_s = time.perf_counter() - t0
    rt = resolve(SEED_PRESET_TASK)  # the seed's problem: Table 3 body, node-only limits
    P = rt.P
    lbx, ubx, lbg, ubg = built.bounds(rt)
    built.callback.lbg, built.callback.ubg = lbg, ubg
    x0 = next(iter(built.initial_guess(rt)))  # first deterministic guess
    return built, build_s, P, x0, lbx, ubx, lbg, ubg


def _derivative_functions(built, P):
    nlp = built.solver.oracle()  # (x, p) -> (f, g), the very NLP Ipopt solves
    x = ca.SX.sym("x", nlp.size1_in(0))
    f, g = nlp(x, P)
    fg = ca.Function("f_grad", [x], [f, ca.gradient(f, x)])
    gj = ca.Function("g_jac", [x], [g, ca.jacobian(g, x)])
    return fg, gj


def _violation(g, x, lbx, ubx, lbg, ubg) -> float:
    v = np.r_[np.maximum(lbg - g, 0), np.maximum(g - ubg, 0), np.maximum(lbx - x, 0), np.maximum(x - ubx, 0)]
    return float(v.max())


def run_slsqp(fg, gj, x0, lbx, ubx, lbg, ubg, maxiter=1000):
    eq = np.isfinite(lbg) & np.isfinite(ubg) & (lbg == ubg)
    lo = np.isfinite(lbg) & ~eq
    hi = np.isfinite(ubg) & ~eq
    cache = {}

    def gjac(x):
        key = x.tobytes()
        if key not in cache:
            cache.clear()
            g, J = gj(x)
            cache[key] = (np.asarray(g).ravel(), np.asarray(J))  # dense J for SLSQP
        return cache[key]

    def fun(x):
        f, df = fg(x)
        return float(f), np.asarray(df).ravel()

    cons = [
        {"type": "eq", "fun": lambda x: gjac(x)[0][eq] - lbg[eq], "jac": lambda x: gjac(x)[1][eq]},
        {"type": "ineq",
         "fun": lambda x: np.r_[gjac(x)[0][lo] - lbg[lo], ubg[hi] - gjac(x)[0][hi]],
         "jac": lambda x: np.r_[gjac(x)[1][lo], -gjac(x)[1][hi]]},
    ]
    t0, c0 = time.perf_counter(), time.process_time()
    res = minimize(fun, x0, jac=True, method="SLSQP", bounds=list(zip(lbx, ubx)), constraints=cons,
                   options={"maxiter": maxiter, "ftol": 1e-10})
    dt, cpu = time.perf_counter() - t0, time.process_time() - c0
    g = np.asarray(gj(res.x)[0]).ravel()
    return dt, res, _violation(g, res.x, lbx, ubx, lbg, ubg), cpu


def run_ipopt(built, P, x0, lbx, ubx, lbg, ubg):
    t0, c0 = time.perf_counter(), time.process_time()
    sol = built.solver(x0=x0, p=P, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
    dt, cpu = time.perf_counter() - t0, time.process_time() - c0
    stats = built.solver.stats()
    x = np.asarray(sol["x"]).ravel()
    return dt, stats, float(sol["f"]), _violation(np.asarray(sol["g"]).ravel(), x, lbx, ubx, lbg, ubg), x, cpu


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=7, help="Ipopt runs")
    ap.add_argument("--slsqp-runs", type=int, default=3, help="SLSQP runs (slow)")
    args = ap.parse_args(argv)

    built, build_s, P, x0, lbx, ubx, lbg, ubg = _problem()
    fg, gj = _derivative_functions(built, P)
    print(f"paper NLP: {built.nx} variables, {built.ng} constraints; Ipopt build {build_s:.3f} s (excluded); "
          f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")

    run_ipopt(built, P, x0, lbx, ubx, lbg, ubg)  # warm-up (first call allocates)
    ip = [run_ipopt(built, P, x0, lbx, ubx, lbg, ubg) for _ in range(args.runs)]
    ip_t = [r[0] for r in ip]
    _, ip_stats, ip_f, ip_viol, ip_x, _ = ip[-1]
    ip_cpu = statistics.median(r[-1] for r in ip)

    sq = [run_slsqp(fg, gj, x0, lbx, ubx, lbg, ubg) for _ in range(args.slsqp_runs)]
    sq_t = [r[0] for r in sq]
    _, sq_res, sq_viol, _ = sq[-1]
    sq_cpu = statistics.median(r[-1] for r in sq)

    med_ip, med_sq = statistics.median(ip_t), statistics.median(sq_t)
    print(f"{'solver':8s} {'median_s':>9s} {'min_s':>8s} {'runs':>4s} {'iters':>5s} {'success':>7s} "
          f"{'objective':>12s} {'max_viol':>9s}")
    print(f"{'ipopt':8s} {med_ip:9.4f} {min(ip_t):8.4f} {len(ip_t):4d} {ip_stats['iter_count']:5d} "
          f"{str(bool(ip_stats['success'])):>7s} {ip_f:12.6g} {ip_viol:9.2e}")
    print(f"{'slsqp':8s} {med_sq:9.4f} {min(sq_t):8.4f} {len(sq_t):4d} {sq_res.nit:5d} "
          f"{str(bool(sq_res.success)):>7s} {sq_res.fun:12.6g} {sq_viol:9.2e}   ({sq_res.message})")
    print(f"ratio slsqp/ipopt (medians): {med_sq / med_ip:.1f}x   "
          f"targets: ipopt <= 0.1 s [{'met' if med_ip <= 0.1 else 'NOT met'}], "
          f">= 40x [{'met' if med_sq / med_ip >= 40 else 'NOT met'}]")
    print(f"ratio of the fastest runs (less sensitive to other load): {min(sq_t) / min(ip_t):.1f}x")
    print(f"CPU time medians (process_time; what an idle machine would show): ipopt {ip_cpu:.4f} s, "
          f"slsqp {sq_cpu:.4f} s, ratio {sq_cpu / ip_cpu:.1f}x")
    print(f"solutions: |x_ipopt - x_slsqp|_inf = {np.max(np.abs(ip_x - sq_res.x)):.3e}")
    return 0


if __name__ == "__main__":
    raise SystemExit(figures.run(main, "slsqp", "Ipopt against scipy SLSQP",
                         "The seed's 75-variable paper-mode NLP, the same problem for both (docs/benchmarks.md)."))
