"""Objectives that see the subject's strength (docs/capacity.md; model/strength.py, Anderson et
al. 2007), tried against two product criteria: percent capable never rising with the box mass
on the floor-to-bench lift (tests/solve/test_capable_lifts.py) and legs that lead
(tests/solve/test_relative_phase.py).

    .venv/bin/python bench/strength_objective_trials.py [--out docs/figures/strength_objective_trials.md] VARIANT ...

(--out: the file's header written if it does not exist, then each variant's block appended.)

A variant is "baseline" or parts joined by "+":
  "snet:w"   the effort term's ankle, knee and hip shares (τ_i / s_i)² (s_i the constant torque
             scale) replaced by w · (τ_i / S_i(q, q̇))², τ the net torque, S_i the subject's
             strength (problem/capacity.py strength_limits: posture- and velocity-dependent,
             flexion or extension blended by the sign of τ over a few N·m);
  "peak:w"   w · Σ_i (τ_i / S_i)¹⁰ at every sample: a smooth stand-in for a min-max of the
             strength share (the largest share dominates; not a slack variable, so not
             monotone by construction);
  "held:1"   the tasks solved with capacity "held" (passive tissue in the dynamics, the
             subject's strength held as the limit);
  "placement:w", "effort:w", "limits:w", "accel:w"  a default weight set to w;
  any kind of bench/legs_lead_trials.py's `_extra_term` ("low_back:w", "hip_limit:w", ...).
None of them changes the package: each patches it in its own process (the running cost gets
q̇: the paper transcription's objective is rebuilt with q̇ at its time sequences, the
collocation grid's node and midpoint costs take the q̇ they carry). Per variant it prints:
(a) the floor-to-bench lift at 2 to 24 kg: outcome, Ipopt iterations, women's and men's percent
capable (analysis/capable.py), and whether each never rises with the mass; (b) the criteria of
tests/solve/test_human_posture.py on the seed and floor-to-bench lifts (bench/legs_lead_trials.py
`_criteria`); (c) the fraction of each extension done by 30 % of the lift
(bench/relative_phase.py); (d) the fully predictive mean segment-angle RMSE on Millard's three
stoops, held out (bench/postures_millard.py's "predicted" case); (e) iterations and CPU time of
the 12 kg floor-to-bench solve.
"""

from __future__ import annotations

import copy
import inspect
import os
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "backend"))
sys.path.insert(0, str(HERE.parent / "tests"))
sys.path.insert(0, str(HERE))

MASSES_KG = tuple(float(m) for m in range(2, 25, 2))
SIGN_WIDTH_NM = 5.0  # torque over which flexion and extension strength are blended
TASK_EXTRA: dict = {}
WEIGHT_KEYS = {"placement": "placement_posture", "effort": "dynamic_effort", "limits": "joint_limits",
               "accel": "joint_acceleration"}


def _strength_share(tau, q, qd, P):
    """τ_i / S_i(q, q̇) for ankle, knee, hip (CasADi), S by the sign of τ (smoothly)."""
    import casadi as ca

    from liftsim.problem import capacity as cap

    flex, ext = cap.strength_limits(q, qd, P)
    out = []
    for i, j in enumerate(cap.STRENGTH_JOINTS):
        g = 0.5 * (1 + ca.tanh(tau[j] / SIGN_WIDTH_NM))  # 1: flexion torque, 0: extension
        S = g * flex[i] + (1 - g) * ext[i]
        out.append(tau[j] / S)
    return out


def _patch_transcriptions() -> None:
    """Give the running cost q̇ (keyword qd) in both transcriptions."""
    import casadi as ca

    from liftsim.problem import constraints as con
    from liftsim.problem import objectives as obj
    from liftsim.transcription import collocation as col
    from liftsim.transcription import paper

    def cost_function():
        q, qd, qdd, tau = (ca.SX.sym(n, 5) for n in ("q", "qd", "qdd", "tau"))
        P, s = ca.SX.sym("P", con.N_PARAMS), ca.SX.sym("s")
        return ca.Function("paper_cost_qd", [q, qd, qdd, tau, P, s], [obj.running_cost(tau, qdd, P, q, s, qd=qd)],
                           ["q", "qd", "qdd", "tau", "P", "s"], ["cost"])

    paper._cost_function = cost_function
    src = textwrap.dedent(inspect.getsource(paper.Paper.__init__))
    old = 'local(_cost_function(), q=Q[:, j], qdd=QDD[:, j]'
    assert old in src, "paper.Paper.__init__ changed: the cost call was not found"
    src = src.replace(old, 'local(_cost_function(), q=Q[:, j], qd=QD[:, j], qdd=QDD[:, j]')
    ns: dict = {}
    exec(compile(src, paper.__file__, "exec"), paper.__dict__, ns)
    paper.Paper.__init__ = ns["__init__"]

    def node_cost(z, P, s):
        return obj.running_cost(z[15:20], z[10:15], P, z[0:5], s, qd=z[5:10])

    def midpoint_cost(z0, z1, tau_m, P, h, s):
        qm, qdm = col._midpoint(z0, z1, h)
        return obj.running_cost(tau_m, (z0[10:15] + z1[10:15]) / 2, P, qm, s, qd=qdm)

    col._node_cost, col._midpoint_cost = node_cost, midpoint_cost


def _apply(variant: str) -> None:
    from legs_lead_trials import _extra_term

    from liftsim.problem import default_weights
    from liftsim.problem import objectives as obj
    from liftsim.problem.params import param

    if variant == "baseline":
        return
    w_snet = w_peak = 0.0
    terms = []
    for part in variant.split("+"):
        kind, w = part.split(":")
        if kind == "snet":
            w_snet = float(w)
        elif kind == "peak":
            w_peak = float(w)
        elif kind == "held":
            TASK_EXTRA["capacity"] = "held"
        elif kind in WEIGHT_KEYS:
            default_weights.HUMAN_LIFT_WEIGHTS[WEIGHT_KEYS[kind]] = float(w)
        else:
            terms.append(_extra_term(kind, float(w)))
    _patch_transcriptions()
    base = obj.running_cost

    def running_cost(tau, qdd, P, q=None, s=0.0, qd=None):
        c = base(tau, qdd, P, q, s)
        if q is None:
            return c
        if qd is not None and (w_snet or w_peak):
            share = _strength_share(tau, q, qd, P)
            sc = param(P, "tau_scale")
            we = param(P, "weights")[1]
            if w_snet:  # the lower joints' effort on the subject's strength, not the constant scale
                c = c + we * sum(w_snet * share[i] ** 2 - (tau[i] / sc[i]) ** 2 for i in range(3))
            if w_peak:
                c = c + w_peak * sum(share[i] ** 10 for i in range(3))
        for term in terms:
            c = c + (term(q, tau, P, s) if term.__code__.co_argcount == 4 else term(q, tau, P))
        return c

    obj.running_cost = running_cost


def _never_rises(ps: list[float]) -> bool:
    return all(b <= a + 1e-9 for a, b in zip(ps, ps[1:]))


def run(variant: str) -> None:
    _apply(variant)
    from legs_lead_trials import _criteria
    from relative_phase import fractions
    from solve.test_human_posture import FLOOR_TO_BENCH, LIFTS

    from liftsim.measure import from_json
    from liftsim.measure.compare import compare_lift
    from liftsim.measure.task import extract_task, lift_phase
    from liftsim.problem.errors import SolveFailed
    from liftsim.solve import solve_task

    print(f"== {variant}", flush=True)
    # (b), (c), (e): the two lifts
    for name, task in LIFTS.items():
        c0, w0 = time.process_time(), time.perf_counter()
        try:
            r = solve_task({**task, **TASK_EXTRA})
        except SolveFailed as exc:
            print(f"  {name:<15} FAILED {exc.reason[:120]}", flush=True)
            continue
        cpu, wall = time.process_time() - c0, time.perf_counter() - w0
        s = r["solver"]
        its = s["iterations"] if "paper_iterations" not in s else f"{s['paper_iterations']} + {s['iterations']}"
        f = fractions(r)
        order = "yes" if f["knee"] > f["hip"] > f["trunk"] else "no "
        print(f"  {name:<15} iterations {its} ({s['structure_key'].split('/')[0]}), cpu {cpu:.1f} s, wall {wall:.1f} s | "
              f"phase knee {f['knee']:5.2f} hip {f['hip']:5.2f} trunk {f['trunk']:5.2f} order {order}", flush=True)
        print(f"  {'':<15} {_criteria(r)}", flush=True)
    # (d) Millard, fully predictive, held out
    errs = []
    for n in (1, 2, 3):
        m = from_json((HERE / "data" / "millard2017" / f"stoop{n}.json").read_text())
        ph = lift_phase(m)
        try:
            res = solve_task({**extract_task(m, ph, body="recording", postures=(), during=()), **TASK_EXTRA})
            errs.append(compare_lift(res, m, ph, with_verdicts=False)["segment_angles"]["mean_rmse_deg"])
        except (SolveFailed, ValueError) as exc:
            print(f"  stoop{n} FAILED {str(exc)[:90]}")
    print("  Millard predicted RMSE " + " ".join(f"{e:.2f}" for e in errs)
          + f" mean {np.mean(errs):.2f} ({len(errs)} of 3)", flush=True)
    # (a) the mass sweep
    pct = {"women": [], "men": []}
    for m in MASSES_KG:
        t = copy.deepcopy(FLOOR_TO_BENCH)
        t["box"]["mass"] = m
        try:
            r = solve_task({**t, **TASK_EXTRA})
        except SolveFailed as exc:
            s = exc.result["solver"] if exc.result else {}
            print(f"  {m:4.0f} kg {s.get('outcome', 'failed'):<11} iterations {s.get('iterations', '')} | "
                  f"{exc.reason.split('. (The solver')[0][:100]}", flush=True)
            continue
        s, c = r["solver"], r["analysis"]["capable"]
        its = s["iterations"] if "paper_iterations" not in s else f"{s['paper_iterations']} + {s['iterations']}"
        a = r["trajectory"]["joint_angles_deg"]
        for g in pct:
            pct[g].append(c[g]["percent"])
        print(f"  {m:4.0f} kg solved      iterations {its} ({s['structure_key'].split('/')[0]}) | lift-off knee "
              f"{a['knee'][0]:3.0f} hip {a['hip'][0]:3.0f}, placement knee {a['knee'][-1]:3.0f} hip {a['hip'][-1]:3.0f} | "
              f"women {c['women']['percent']:5.1f} ({c['women']['joint']}) men {c['men']['percent']:5.1f} "
              f"({c['men']['joint']})", flush=True)
    print(f"  percent capable never rises: women {_never_rises(pct['women'])}, men {_never_rises(pct['men'])}",
          flush=True)


ABOUT = ("Per variant (bench/strength_objective_trials.py's docstring says what each changes): the two lifts of "
         "tests/solve/test_human_posture.py (Ipopt iterations, the structure that solved it, CPU time of the "
         "process and wall time, the fraction of each extension done by 30 % of the lift, the posture criteria "
         "as bench/legs_lead_trials.py prints them), Millard's three stoops fully predictive (held out), then the "
         "floor-to-bench lift at 2 to 24 kg with percent capable (iterations \"a + b\": the paper transcription's "
         "a, failing, then the collocation fallback's b). Variants run in their own processes, up to three side by "
         "side, in several runs on the shared 2-core machine: each block ends with the load average when it "
         "finished; times are indicative, iterations are not.")


def main(variants: list[str], out: Path | None = None, jobs: int = int(os.environ.get("TRIAL_JOBS", "3"))) -> None:
    if out is not None and not out.exists():
        from figures import write

        write(out, "Objectives that see the subject's strength: trials", ABOUT, [])
    procs = []
    for v in variants:
        procs.append((v, subprocess.Popen([sys.executable, __file__, "--one", v], stdout=subprocess.PIPE,
                                          stderr=subprocess.DEVNULL, text=True)))
        while sum(p.poll() is None for _, p in procs) >= jobs:
            time.sleep(1)
    for v, p in procs:
        text, _ = p.communicate()
        load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
        lines = "".join(ln + "\n" for ln in text.splitlines() if not ln.startswith("Warn")) + f"  (load average {load})\n"
        print(lines, end="", flush=True)
        if out is not None:
            with out.open("a") as fh:
                fh.write("```text\n" + lines + "```\n\n")


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--one":
        run(sys.argv[2])
    else:
        args = sys.argv[1:]
        out = None
        if args[:1] == ["--out"]:  # append each variant's block to a docs/figures file (its header written once)
            out, args = Path(args[1]), args[2:]
        main(args, out)
