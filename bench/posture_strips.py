"""Posture strips of the seed lift in the default preset and in the seed preset, for the docs.

    .venv/bin/python bench/posture_strips.py [--out docs]

`--workplace-only`: only docs/posture-near-face-bench.svg and docs/posture-shelf-over-start.svg
(the measured-surface lifts of tests/problem/test_measured_surfaces.py, surfaces drawn grey),
their numbers printed, not written to docs/figures/posture_strips.md (which holds every strip's).
Writes docs/posture-default.svg, docs/posture-seed.svg and docs/posture-floor-to-bench.svg (the
floor-to-bench lift of tests/solve/test_human_posture.py; stick figures from the result's
`trajectory.points`, the box from `trajectory.box_corners`, the floor at −ankle_height, at 7
evenly spaced times) and prints the key numbers quoted in README.md and docs/engine.md. Also
writes docs/posture-millard-stoop1.svg: Millard 2017's stoop1 as recorded (its inverse
kinematics on the task's body, measure/motion.py), then predicted from the task that
`POST /measurements/{id}/task` makes with `{"postures": ["start", "end"], "body": "recording"}`
(start, end and one frame at half time observed), the same with `"during": []` (start and end
only), and with nothing observed (docs/postures.md).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from liftsim.problem.task import SEED_PRESET_TASK, SEED_TASK
from liftsim.solve import solve_task

CHAIN = ("ankle", "knee", "hip", "shoulder", "elbow", "wrist")
N_FRAMES = 7
SCALE = 110.0  # px per m


def strip_svg(result: dict, title: str) -> str:
    tr, model = result["trajectory"], result["model"]
    t = np.asarray(tr["t"])
    ks = np.linspace(0, len(t) - 1, N_FRAMES).round().astype(int)
    floor = -float(model["ankle_height"])
    head = next(b["length"] for b in model["bodies"] if b["name"] == "head")
    w_frame, top = 1.5, 1.95  # m per frame, m above the floor
    width, height = int(SCALE * w_frame * N_FRAMES), int(SCALE * (top + 0.25)) + 30
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           f'viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">',
           f'<rect width="{width}" height="{height}" fill="white"/>',
           f'<text x="8" y="16" font-size="14">{title}</text>']
    for n, k in enumerate(ks):
        ox = SCALE * (w_frame * n + 0.45)

        def px(x, y):
            return ox + SCALE * x, 24 + SCALE * (top - (y - floor))

        x0, y0 = px(float(model["heel_x"]) - 0.05, floor)
        x1, _ = px(float(model["toe_x"]) + 0.75, floor)
        out.append(f'<line x1="{x0:.1f}" y1="{y0:.1f}" x2="{x1:.1f}" y2="{y0:.1f}" stroke="#999"/>')
        for sf in _regions(result):  # the surfaces the problem imposes (problem/surfaces.py)
            (ax, ay), (bx, by) = px(sf[0], sf[1]), px(sf[0] + 0.45, sf[2])
            out.append(f'<rect x="{ax:.1f}" y="{ay:.1f}" width="{bx - ax:.1f}" height="{by - ay:.1f}" '
                       'fill="#ccc" stroke="#777"/>')
        box = [px(*c) for c in tr["box_corners"][k]]
        out.append('<polygon points="' + " ".join(f"{a:.1f},{b:.1f}" for a, b in box)
                   + '" fill="#f4d9a6" stroke="#a0702a"/>')
        pts = [px(*tr["points"][j][k]) for j in CHAIN]
        out.append('<polyline points="' + " ".join(f"{a:.1f},{b:.1f}" for a, b in pts)
                   + '" fill="none" stroke="#1f4e9c" stroke-width="4" stroke-linejoin="round"/>')
        phi = np.radians(tr["body_angle_deg"]["trunk"][k])
        sx, sy = tr["points"]["shoulder"][k]
        hx, hy = px(sx + head * np.cos(phi), sy + head * np.sin(phi))
        out.append(f'<circle cx="{hx:.1f}" cy="{hy:.1f}" r="{SCALE * 0.09:.1f}" fill="#1f4e9c"/>')
        heel, toe = px(float(model["heel_x"]), floor), px(float(model["toe_x"]), floor)
        ank = px(0.0, 0.0)
        out.append(f'<polygon points="{heel[0]:.1f},{heel[1]:.1f} {toe[0]:.1f},{toe[1]:.1f} '
                   f'{ank[0]:.1f},{ank[1]:.1f}" fill="#1f4e9c"/>')
        a = {j: tr["joint_angles_deg"][j][k] for j in ("knee", "hip")}
        out.append(f'<text x="{ox - 30:.1f}" y="{height - 8}">t={t[k]:.2f} s  knee {a["knee"]:.0f}° '
                   f'hip {a["hip"]:.0f}°</text>')
    out.append("</svg>")
    return "\n".join(out)


def _regions(result: dict) -> list[tuple[float, float, float]]:
    """(edge_x, top_y, bottom_y) of every imposed surface of a solved task (model frame)."""
    from liftsim.problem.resolved import resolve
    from liftsim.problem.surfaces import task_surfaces

    rt = resolve(result["task"])
    return [(s.edge_x, s.top_y, s.bottom_y) for s in task_surfaces(rt.task, rt.body.ankle_height).values()
            if s.obstacle]


def key_numbers(result: dict) -> str:
    tr, a, s = result["trajectory"], result["analysis"], result["solver"]
    q = {j: (tr["joint_angles_deg"][j][0], tr["joint_angles_deg"][j][-1]) for j in tr["joint_angles_deg"]}
    fmt = lambda i: "[" + ", ".join(f"{q[j][i]:.0f}" for j in ("ankle", "knee", "hip", "shoulder", "elbow")) + "]"  # noqa: E731
    peak = s["peak_dense_torque_over_limit"]
    li = "n/a (outside NIOSH's ranges)" if a["niosh"]["LI"] is None else f"{a['niosh']['LI']:.2f}"
    return (f"start {fmt(0)} end {fmt(1)} deg; peak compression {a['low_back']['peak_compression_N']:.0f} N; "
            f"LI {li}; peak torque/limit " + ", ".join(f"{j} {v:.2f}" for j, v in peak.items())
            + f"; min clearance {100 * s['min_dense_clearance_m']:.1f} cm; TMA margin "
            f"{100 * a['balance']['min_margin_m']:.1f} cm; {s['iterations']} iterations, "
            f"{len(s.get('refinement', {}).get('rounds', []))} refinement rounds")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=str(Path(__file__).resolve().parents[1] / "docs"))
    ap.add_argument("--workplace-only", action="store_true", help="only the measured-surface lifts")
    args = ap.parse_args()
    out = Path(args.out)
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    if args.workplace_only:
        return workplace_strips(out)
    from solve.test_human_posture import FLOOR_TO_BENCH

    for name, task, title in (("default", SEED_TASK, "Seed lift, default preset (1.70 m, 65 kg; limits held everywhere)"),
                              ("seed", SEED_PRESET_TASK, "Seed lift, seed preset (Table 3 body, AAOS ranges, limits at the 10 sequences)"),
                              ("floor-to-bench", FLOOR_TO_BENCH, "Floor to bench, default preset (1.60 m, 55 kg; 12 kg box)")):
        r = solve_task(task)
        (out / f"posture-{name}.svg").write_text(strip_svg(r, title))
        print(f"{name}: {key_numbers(r)}")
    (out / "posture-millard-stoop1.svg").write_text(millard_strips())
    workplace_strips(out)


def workplace_strips(out: Path) -> None:
    """The lifts of tests/problem/test_measured_surfaces.py: a bench at the box's near face and a
    shelf over the start box (docs/workplace.md)."""
    from problem.test_measured_surfaces import SHELF_OVER_START, floor_to_bench

    for name, task, title in (("near-face-bench", floor_to_bench(), "Floor to bench, the bench measured at the box's near face"),
                              ("shelf-over-start", SHELF_OVER_START, "Floor to a shelf measured over the floor box")):
        r = solve_task(task)
        how = r["solver"].get("transcription_fallback", {}).get("to", r["task"]["transcription"])
        (out / f"posture-{name}.svg").write_text(strip_svg(r, f"{title} ({how['kind']})"))
        print(f"{name}: {key_numbers(r)}")


def millard_strips() -> str:
    """Recorded and predicted stoop1, four strips stacked in one SVG."""
    from liftsim.measure import from_json
    from liftsim.measure.motion import measured_result
    from liftsim.measure.task import extract_task, lift_phase

    m = from_json((Path(__file__).resolve().parent / "data" / "millard2017" / "stoop1.json").read_text())
    ph = lift_phase(m)
    mid = extract_task(m, ph, postures=("start", "end"), body="recording")
    ends = extract_task(m, ph, postures=("start", "end"), during=(), body="recording")
    strips = [strip_svg(measured_result(m, ends, ph.window), "Millard 2017 stoop1, as recorded"),
              strip_svg(solve_task(mid), "predicted, start, end and the frame at half time observed"),
              strip_svg(solve_task(ends), "predicted, start and end observed"),
              strip_svg(solve_task(extract_task(m, ph, body="recording")), "predicted, nothing observed (default)")]
    sizes = [(float(s.split('width="')[1].split('"')[0]), float(s.split('height="')[1].split('"')[0])) for s in strips]
    width, y, body = max(w for w, _ in sizes), 0.0, []
    for s, (_, h) in zip(strips, sizes):
        body.append(f'<g transform="translate(0,{y:.0f})">{s}</g>')
        y += h
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0f}" height="{y:.0f}" font-family="sans-serif" '
            f'font-size="11">' + "".join(body) + "</svg>")


if __name__ == "__main__":
    import figures

    if "--workplace-only" in sys.argv:  # two of the strips: the figures file keeps every strip's numbers
        sys.exit(main())
    with figures.tee(figures.FIGURES / "posture_strips.md", "The posture strips' key numbers",
                     'The seed lift in the default and the seed preset, the floor-to-bench lift and the Millard stoop1 strips (docs/objective.md, docs/postures.md): the key numbers printed beside the SVGs this script writes.', markdown=False):
        main()
