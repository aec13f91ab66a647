// Measured lifts (docs/measurements.md): upload a recording (LiftSim JSON/CSV, OpenSim
// .trc/.mot/.sto, C3D), see the lift phase and the task made from it, and solve that task to
// compare the prediction with the recording (#/jobs/{job}/measured/{measurement}); or predict it
// from the recorded start and end postures as well, beside today's prediction
// (#/jobs/{job}/measured/{measurement}/beside/{job}).
import { ApiError, api, type MeasurementView } from "../api/client";
import { clear, fmt, h } from "../dom";

const FORMATS = ["json", "csv", "trc", "mot", "sto", "c3d"];
const EXTRA = [
  ["stature_m", "stature (m)"], ["mass_kg", "body mass (kg)"], ["box_mass_kg", "box mass (kg)"],
  ["box_depth_m", "box depth (m)"], ["box_height_m", "box height (m)"],
] as const;

function formatOf(name: string): string {
  const ext = name.split(".").pop()?.toLowerCase() ?? "";
  return FORMATS.includes(ext) ? ext : "json";
}

async function solved(task: Record<string, unknown>, status: HTMLElement, what: string): Promise<string> {
  const job = await api.submit(task);
  for (;;) {
    const j = await api.job(job.id);
    status.textContent = `${what}: job ${j.id} ${j.status}`;
    if (j.status === "succeeded") return job.id;
    if (j.status === "failed" || j.status === "cancelled") throw new Error(`${what}: job ${j.status}: ${String(j.error ?? "")}`);
    await new Promise((r) => setTimeout(r, 400));
  }
}

async function solveAndCompare(m: MeasurementView, status: HTMLElement): Promise<void> {
  if (!m.task) return;
  status.textContent = "Submitting the measured task…";
  location.hash = `#/jobs/${await solved(m.task, status, "prediction")}/measured/${m.id}`;
}

/** The lift predicted with the recorded start and end postures and the recording's body, overlaid
 * on today's prediction (from the positions alone) and the measurement. */
async function predictFromObserved(m: MeasurementView, status: HTMLElement): Promise<void> {
  if (!m.task) return;
  status.textContent = "Making the task with the observed postures…";
  const observed = (await api.measurementTask(m.id, { postures: ["start", "end"], body: "recording" })).task;
  const [plain, withPostures] = await Promise.all([solved(m.task, status, "prediction"),
    solved({ ...observed, name: `${String(observed.name ?? m.name)}, observed start and end` }, status, "from the observed postures")]);
  location.hash = `#/jobs/${withPostures}/measured/${m.id}/beside/${plain}`;
}

function row(m: MeasurementView): HTMLElement {
  const status = h("span", { class: "muted", id: `measurement-status-${m.id}`, "aria-live": "polite" });
  const phase = m.lift_phase
    ? `${fmt(m.lift_phase.t_start_s, 2)}–${fmt(m.lift_phase.t_end_s, 2)} s (${m.lift_phase.traced})` : "—";
  const button = h("button", {
    type: "button", class: "solve-compare", "data-measurement": m.id, disabled: !m.task,
    title: m.task ? "Solve the measured task and overlay the measurement on the result" : (m.task_error ?? ""),
    onclick: () => { void solveAndCompare(m, status).catch((e: Error) => { status.textContent = e.message; status.classList.add("error-text"); }); },
  }, "Solve and compare");
  const observed = h("button", {
    type: "button", class: "predict-observed", "data-measurement": m.id, disabled: !m.task,
    title: "Impose the recorded start and end postures and the recording's segment lengths; overlay today's prediction too",
    onclick: () => { void predictFromObserved(m, status).catch((e: Error) => { status.textContent = e.message; status.classList.add("error-text"); }); },
  }, "Predict from the observed start and end");
  return h("tr", { "data-measurement": m.id },
    h("td", {}, m.name), h("td", {}, m.source_format), h("td", {}, String(m.n_samples)), h("td", {}, phase),
    h("td", { class: m.task ? "" : "muted" }, m.task ? `duration ${fmt(Number(m.task.duration), 2, "s")}` : (m.task_error ?? "no task")),
    h("td", { class: "row-actions" }, button, " ", observed, " ", status));
}

export function renderMeasurements(main: HTMLElement): void {
  clear(main);
  const file = h("input", { type: "file", id: "measurement-file", accept: FORMATS.map((f) => `.${f}`).join(",") });
  const fields = EXTRA.map(([key, label]) => h("label", {}, `${label} `, h("input", { id: `measurement-${key}`, name: key, inputmode: "decimal", size: 6 })));
  const message = h("p", { id: "measurement-message", "aria-live": "polite" });
  const body = h("tbody", { id: "measurements-body" });
  const refresh = async () => {
    clear(body);
    const list = await api.measurements();
    body.append(...(list.length ? list.map(row) : [h("tr", {}, h("td", { colspan: 6, class: "muted" }, "No measurements yet."))]));
    document.body.dataset.measurementsReady = String(list.length);
  };
  const upload = h("button", {
    type: "button", id: "measurement-upload",
    onclick: () => {
      const f = file.files?.[0];
      if (!f) { message.textContent = "Choose a file first."; return; }
      const query: Record<string, string> = { format: formatOf(f.name), name: f.name.replace(/\.[^.]+$/, "") };
      for (const [key] of EXTRA) query[key] = (document.getElementById(`measurement-${key}`) as HTMLInputElement).value.trim();
      message.className = "";
      message.textContent = "Uploading…";
      void api.uploadMeasurement(f, query).then(async (m) => {
        message.textContent = `Uploaded ${m.name}: ${m.n_samples} samples${m.task ? "; task ready" : `; no task: ${m.task_error}`}`;
        await refresh();
      }).catch((e: Error) => {
        const errs = e instanceof ApiError ? e.problem.errors ?? [] : [];
        message.className = "error-text";
        message.textContent = errs.length ? errs.map((x) => `${x.field}: ${x.message}`).join("; ") : e.message;
      });
    },
  }, "Upload");
  main.append(h("section", { class: "card", "aria-labelledby": "measurements-title" },
    h("h2", { id: "measurements-title" }, "Measured lifts"),
    h("p", { class: "muted" }, "Upload a recorded lift: LiftSim JSON or CSV, OpenSim .trc / .mot / .sto, or C3D. The fields fill what the file does not say (marker files carry no subject or box)."),
    h("div", { class: "measure-form" }, file, ...fields, upload), message,
    h("div", { class: "table-host" }, h("table", { class: "jobs data", id: "measurements-table" },
      h("thead", {}, h("tr", {}, ...["name", "format", "samples", "lift phase", "task", ""].map((c) => h("th", { scope: "col" }, c)))),
      body))));
  void refresh();
}
