"""LiftSim's L5/S1 moment from inverse dynamics of measured lifts, against the data set's own.

Data: the three stoop lifts of a 15 kg box of Millard, Sreenivasa & Mombaur (2017, Front.
Robot. AI 4:41), in LiftSim's measured-lift format (bench/data/millard2017, MIT). Each trial
carries the source's own L5/S1 net moments, top-down and bottom-up
(`reference_series.l5s1_moment_top_down_Nm`, `..._bottom_up_Nm`, extension negative).

For each trial, over its lift phase (box lift-off to placement, while the hands hold the box):
- the measured motion becomes a result-shaped dict (`liftsim.measure.motion.measured_result`:
  the 5-DOF body scaled from the subject's 1.73 m and 81.68 kg, q from the joint centres,
  low-passed at 6 Hz, box at the wrist);
- `liftsim.analysis.low_back` gives the L5/S1 moment (and its hip-based figure for contrast).

Needs `liftsim.measure` (the measured-lift import) and its data extract.

Printed per trial, against each reference: RMSE, the peak-extension error (LiftSim's most
negative moment minus the reference's) and the correlation, in N·m. Then the balance of the
same measured motions against the force plates (measure/compare.py `cop_vs_tma`, as
tests/measure/test_measure_task_compare.py checks it): the TMA (seed eq. (23)) on the scaled
body, and the centre of pressure of body and box (analysis/balance.py) on the scaled and on the
recording's body, RMSE and mean bias in cm. No timing: run it once. Writes what it prints to
docs/figures/l5s1_millard.md.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "backend"))

from liftsim.analysis.low_back import low_back  # noqa: E402
from liftsim.measure import from_json  # noqa: E402
from liftsim.measure.compare import compare_lift  # noqa: E402
from liftsim.measure.motion import measured_result  # noqa: E402
from liftsim.measure.task import extract_task, lift_phase  # noqa: E402

TRIALS = [HERE / "data" / "millard2017" / f"stoop{n}.json" for n in (1, 2, 3)]
REFS = {"top-down": "l5s1_moment_top_down_Nm", "bottom-up": "l5s1_moment_bottom_up_Nm"}


def errors(pred: np.ndarray, ref: np.ndarray) -> dict[str, float]:
    return {"rmse": float(np.sqrt(np.mean((pred - ref) ** 2))), "peak_error": float(pred.min() - ref.min()),
            "ref_peak": float(ref.min()), "corr": float(np.corrcoef(pred, ref)[0, 1])}


def trial(path: Path) -> dict[str, dict[str, dict[str, float]]]:
    m = from_json(path.read_text())
    ph = lift_phase(m)
    res = measured_result(m, extract_task(m, ph), ph.window)
    lb = low_back(res)
    out = {}
    for site, series in (("L5/S1", lb["moment_Nm"]), ("hip-based", lb["hip_based"]["moment_Nm"])):
        pred = np.asarray(series, dtype=float)
        out[site] = {name: errors(pred, np.asarray(m.reference_series[key], dtype=float)[ph.window])
                     for name, key in REFS.items()}
    out["l5s1_from_hip_m"] = lb["l5s1_from_hip_m"]
    out["n"] = len(lb["moment_Nm"])
    return out


def main() -> None:
    print("L5/S1 net moment, LiftSim (inverse dynamics of the measured motion) vs Millard et al. 2017, N·m;")
    print("lift phase of each trial; peak error = LiftSim's peak extension minus the reference's (negative: larger)")
    print(f"{'trial':<7} {'site':<10} {'reference':<10} {'n':>4} {'RMSE':>7} {'peak err':>9} {'ref peak':>9} {'corr':>6}")
    summary: dict[tuple[str, str], list[dict[str, float]]] = {}
    for path in TRIALS:
        r = trial(path)
        for site in ("L5/S1", "hip-based"):
            for ref, e in r[site].items():
                summary.setdefault((site, ref), []).append(e)
                print(f"{path.stem:<7} {site:<10} {ref:<10} {r['n']:>4} {e['rmse']:7.1f} {e['peak_error']:9.1f} "
                      f"{e['ref_peak']:9.1f} {e['corr']:6.2f}")
    print("\nmean over the trials")
    for (site, ref), es in summary.items():
        print(f"  {site:<10} vs {ref:<10}: RMSE {np.mean([e['rmse'] for e in es]):6.1f}, "
              f"peak error {np.mean([e['peak_error'] for e in es]):+6.1f}, corr {np.mean([e['corr'] for e in es]):.2f}")


def balance_rows() -> None:
    print("\nthe measured motion's balance against the force plates (cm; bias = mean model − plate)")
    print(f"{'trial':<7} {'TMA RMSE, scaled':>17} {'CoP RMSE, scaled':>17} {'bias':>6} {'CoP RMSE, recording':>20} {'bias':>6}")
    for path in TRIALS:
        m = from_json(path.read_text())
        ph = lift_phase(m)
        cells = []
        for body in ("scaled", "recording"):
            c = compare_lift(measured_result(m, extract_task(m, ph, body=body), ph.window), m, ph)["cop_vs_tma"]
            bias = float(np.mean(np.asarray(c["measured_model_cop_m"]) - np.asarray(c["measured_cop_x_m"])))
            if body == "scaled":
                cells.append(f"{100 * c['measured_tma_rmse_m']:17.1f}")
            cells.append(f"{100 * c['measured_model_cop_rmse_m']:{17 if body == 'scaled' else 20}.1f} {100 * bias:+6.1f}")
        print(f"{path.stem:<7} " + " ".join(cells))


if __name__ == "__main__":
    sys.path.insert(0, str(HERE))
    import figures

    with figures.tee(figures.FIGURES / "l5s1_millard.md", "The measured Millard stoops: L5/S1 moment and balance",
                     "Inverse dynamics of the three measured stoops of Millard, Sreenivasa & Mombaur 2017 against the "
                     "source's own L5/S1 moments and the force plates (docs/measurements.md, \"Comparison\")."):
        main()
        balance_rows()
