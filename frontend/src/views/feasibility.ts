// Where the recorded lift breaks the model (GET /measurements/{id}/feasibility, measure/feasibility.py):
// each broken constraint with its largest violation and when, and the objective's terms on the
// recording beside the prediction's. Shown with the comparison on the result page.
import type { Feasibility } from "../api/client";
import { fmt, h } from "../dom";

const NAMES: Record<string, string> = {
  range_of_motion: "range of motion", torque_limit: "torque limit", collision: "box–body collision",
  floor: "box above the floor", balance: "balance (centre of pressure on the feet)",
};

function violation(unit: string, v: number): string {
  return unit === "m" ? fmt(v * 100, 1, "cm") : fmt(v, 1, unit === "deg" ? "°" : unit);
}

export function feasibilityCard(f: Feasibility): HTMLElement {
  const rows = f.broken.map((b) => h("tr", { "data-constraint": `${b.constraint}:${b.what}` },
    h("th", { scope: "row" }, `${NAMES[b.constraint] ?? b.constraint}: ${b.what}`),
    h("td", {}, violation(b.unit, b.max_violation)), h("td", {}, fmt(b.t_s, 2, "s")),
    h("td", {}, `${fmt(b.broken_from_s, 2)}–${fmt(b.broken_to_s, 2)} s`)));
  const rec = f.objective.recording, pred = f.objective.prediction;
  const terms = Object.keys(rec?.terms ?? {}).filter((k) => (rec?.weights[k] ?? 0) > 0);
  const objective = h("table", { class: "data", id: "feasibility-objective" },
    h("caption", {}, "Objective terms, (10/T)∫term dt (problem/objectives.py), with the task's weights"),
    h("thead", {}, h("tr", {}, ...["term", "weight", "recording", "prediction"].map((x) => h("th", { scope: "col" }, x)))),
    h("tbody", {}, ...terms.map((k) => h("tr", {}, h("th", { scope: "row" }, k), h("td", {}, fmt(rec?.weights[k], 4)),
      h("td", {}, fmt(rec?.terms[k], 3)), h("td", {}, fmt(pred?.terms[k], 3)))),
    h("tr", { class: "total" }, h("th", { scope: "row" }, "weighted total"), h("td", {}),
      h("td", {}, fmt(rec?.weighted_total, 3)), h("td", {}, fmt(pred?.weighted_total, 3)))));
  return h("section", { class: "card", id: "feasibility", "aria-labelledby": "feasibility-title" },
    h("h3", { id: "feasibility-title" }, "Where the recorded lift breaks the model (on this task's body)"),
    f.broken.length
      ? h("table", { class: "data", id: "feasibility-broken" },
        h("caption", {}, "Largest violation, its time and the span it lasts (s from lift-off)"),
        h("thead", {}, h("tr", {}, ...["constraint", "by", "at", "broken"].map((x) => h("th", { scope: "col" }, x)))),
        h("tbody", {}, ...rows))
      : h("p", { id: "feasibility-none" }, `The recorded motion keeps every checked constraint (${f.checked.map((c) => NAMES[c] ?? c).join(", ")}).`),
    h("div", { class: "table-host" }, objective),
    h("p", { class: "small muted" }, "A recording the model calls infeasible, or cheaper than its own prediction, points at the model."));
}
