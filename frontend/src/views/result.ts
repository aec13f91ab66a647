// Result view: summary, downloads, 3D playback, and the seed's figures made interactive —
// joint angles (Fig. 6/8), joint torques with their limits (Fig. 7), TMA between heel and toe
// (Fig. 9) on one shared time cursor, and the stick-figure posture strip (Fig. 6).
// Every box has its height reserved in CSS before data arrives, so nothing shifts.
import { api, documentedPaths, urls, type MeasuredComparison } from "../api/client";
import type { JobView, Result } from "../api/types";
import { JOINTS, balanceMargin, peakAbs } from "./lift";
import { COLORS, clear, fmt, h } from "../dom";
import { feasibilityCard } from "./feasibility";
import { display, level, loadColumns } from "../columns";
import { postureStrip, type PostureStrip } from "../charts/posture";
import { destroyAll, setCursorTime, timeChart, type LineSpec, type RefLine } from "../charts/timeseries";
import { fetchSceneDescription } from "../scene/describe";
import { sceneEmbed, type SceneEmbed } from "../scene/embed";
import { ghostFromHash, ghostPicker, ghostSceneUrl } from "../scene/ghost_picker";
import { failureBlock, showFailed } from "./failure";
import { nioshTable, type Niosh } from "./niosh_table";
import { balanceReading } from "../levels";
import { redesignBlock, redesignSentence, type Change } from "./redesign";
import { squatOffer } from "./technique_offer";

let activeScene: SceneEmbed | null = null;

function constant(n: number, v: number): number[] {
  return new Array<number>(n).fill(v);
}

/** The verdict on the task, read first: headline and reasons worst first (analysis.overall),
 * each in its band's colour (ok, warn, high, bad: green, amber, orange, red); below a verdict
 * that is not acceptable, what would make it so (views/redesign.ts) when `jobId` is given. */
export function overallVerdict(r: Result, jobId?: string, redesignOf?: string | null): HTMLElement | null {
  const o = r.analysis?.overall;
  if (!o) return null;
  return h("section", { class: `overall ${o.level}`, id: "verdict-overall", "aria-labelledby": "verdict-headline", "data-level": o.level },
    h("h3", { id: "verdict-headline" }, o.headline),
    h("ol", { id: "verdict-reasons" }, ...o.reasons.map((x) => h("li", { class: x.level, "data-topic": x.topic, "data-level": x.level }, x.text))),
    redesignPart(r, jobId, redesignOf));
}

function redesignPart(r: Result, jobId?: string, redesignOf?: string | null): HTMLElement | null {
  const changes = (r.analysis as { redesign?: Change[] }).redesign, task = r.task as Record<string, unknown>;
  if (redesignOf) {
    return h("p", { id: "redesign-of", class: "muted" }, "A change suggested by the redesign of ",
      h("a", { href: `#/jobs/${redesignOf}` }, `job ${redesignOf.slice(0, 8)}`), ", solved as a task of its own.");
  }
  const red = r.analysis?.overall?.level !== "ok" || ((r.solver as { outcome?: string }).outcome ?? "solved") !== "solved";
  return jobId && red ? redesignBlock(jobId, task, changes) : redesignSentence(changes, task);
}

export function summaryPanel(r: Result): HTMLElement {
  const s = r.solver, tr = r.trajectory, an = r.analysis ?? {};
  const limits = r.model.joint_torque_limits_Nm ?? {};
  // percent capable (analysis.capable), when the analysis has it, replaces the strength share
  const capable = (an as { capable?: Record<"women" | "men", { per_joint?: Record<string, number> } | undefined> }).capable;
  const tmaMargin = an.balance?.min_margin_m ?? Math.min(...balanceMargin(r));
  const copMargin = an.balance?.min_cop_margin_m ?? undefined;
  const peakC = an.low_back?.peak_compression_N;
  const li = an.niosh?.LI ?? undefined; // null when the RWL is 0 (openapi.yaml, Niosh.LI)
  const objective = typeof r.task.objective === "string" ? r.task.objective : "weighted";
  // a `stacked` reading (a sentence, not a figure) goes under its label rather than beside it
  const dl = (term: string, value: string | HTMLElement, id: string, cls = "", stacked = false) =>
    [h("dt", { class: stacked ? "stacked" : "" }, term), h("dd", { id: `summary-${id}`, class: `${cls}${stacked ? " stacked" : ""}`.trim() }, value)];
  const peaks = h("table", { class: "peaks", id: "summary-peaks" },
    h("caption", {}, capable ? "Peak joint torque and the share of women and men strong enough at that joint" : "Peak joint torque and the share of the joint's strength (torque limit) it uses"),
    h("thead", {}, h("tr", {}, h("th", { scope: "col" }, "joint"), h("th", { scope: "col" }, "τ (N·m)"), h("th", { scope: "col" }, "at (s)"),
      ...(capable ? [h("th", { scope: "col" }, "women capable"), h("th", { scope: "col" }, "men capable")] : [h("th", { scope: "col" }, "of strength")]))),
    h("tbody", {}, ...JOINTS.map((j) => {
      const p = peakAbs(tr.t, tr.joint_torques_Nm[j] ?? []);
      const lim = limits[j];
      const ratio = lim ? Math.abs(p.value) / Math.abs(p.value >= 0 ? lim[1] : lim[0]) : NaN;
      return h("tr", {}, h("th", { scope: "row" }, j), h("td", {}, fmt(p.value, 1)), h("td", {}, fmt(p.t, 2)),
        ...(capable ? (["women", "men"] as const).map((g) => {
          const pc = capable[g]?.per_joint?.[j];
          return h("td", { class: level(`capable_${g}_percent`, pc), "data-capable": g }, typeof pc === "number" ? `${display(`capable_${g}_percent`, pc)} %` : "—");
        }) : [h("td", { class: level("peak_torque_ratio", ratio) }, Number.isFinite(ratio) ? `${Math.round(ratio * 100)} %` : "—")]));
    })));
  const bal = balanceReading(copMargin, r.task.balance ?? "feet", an.balance?.cop_x_m as number[] | undefined, r.model.heel_x, r.model.toe_x);
  const solver = h("details", { id: "solver-details" },
    h("summary", {}, `Solver details: ${s.success ? "converged" : `did not converge (${s.status ?? "failed"})`}`),
    h("dl", {},
      ...dl("Converged", s.success ? "yes" : `no (${s.status ?? "failed"})`, "success", s.success ? "" : "bad"),
      ...dl("Objective", `${fmt(s.objective, 4)} (${objective})`, "objective"),
      ...dl("Solve time", `${fmt(s.solve_time_s, 2, "s")}${(s as { solver_reused?: boolean }).solver_reused ? " (cached solver)" : s.build_time_s !== undefined ? ` + build ${fmt(s.build_time_s, 2, "s")}` : ""}`, "solve-time"),
      ...dl("Iterations", String(s.iterations ?? "—"), "iterations"),
      ...fallbackRow(s as FallbackSolver, dl),
      ...dl("Seed TMA (body without the box), closest to heel or toe", `${display("min_margin_m", tmaMargin)} cm`, "margin", "muted")));
  return h("div", { class: "summary-inner" },
    h("dl", {},
      ...dl("NIOSH LI", li === undefined ? "—" : display("LI", li), "li", level("LI", li)),
      ...dl(`L5/S1 compression, peak (limits ${an.low_back?.action_limit_N ?? 3400} / ${an.low_back?.max_limit_N ?? 6400} N)`, peakC === undefined ? "—" : `${display("peak_compression_N", peakC)} N`, "compression",
        level("peak_compression_N", peakC)),
      ...dl("Balance (centre of pressure), closest to heel or toe", bal.text, "balance", bal.level, bal.atBound),
    ),
    peaks, solver);
}

/** A result the collocation grid gave after the paper transcription found no motion: the
 * engine's note, and what the paper transcription spent before it (solver.transcription_fallback). */
type FallbackSolver = { transcription_fallback?: { note: string }; paper_iterations?: number; paper_solve_time_s?: number };

function fallbackRow(s: FallbackSolver, dl: (term: string, value: string, id: string, cls?: string, stacked?: boolean) => HTMLElement[]): HTMLElement[] {
  const fb = s.transcription_fallback;
  if (!fb) return [];
  const before = s.paper_iterations !== undefined ? ` (before it, the paper transcription: ${s.paper_iterations} iterations, ${fmt(s.paper_solve_time_s, 2, "s")})` : "";
  return dl("Transcription", `${fb.note}${before}`, "fallback", "", true);
}

export async function downloadLinks(id: string): Promise<HTMLElement> {
  const paths = await documentedPaths();
  const has = (p: string) => paths.size === 0 || paths.has(`/api/v1/jobs/{job_id}/${p}`);
  const link = (href: string, text: string, file: string) => h("a", { href, download: file, class: "button" }, text);
  return h("div", { class: "downloads", id: "downloads" },
    link(urls.resultJson(id), "Result JSON", `liftsim-${id}.json`),
    has("result.csv") ? link(urls.export(id, "result.csv"), "CSV", `liftsim-${id}.csv`) : null,
    has("result.sto") ? link(urls.export(id, "result.sto"), "OpenSim .sto", `liftsim-${id}.sto`) : null,
    has("report.html") ? h("a", { href: urls.export(id, "report.html"), target: "_blank", rel: "noopener", class: "button" }, "Report") : null,
  );
}

/** A series on normalised time (n samples over [0, 1]) read at the result's times. */
export function onResultTime(r: Result, values: number[]): number[] {
  const t = r.trajectory.t, T = t[t.length - 1] - t[0] || 1, m = values.length - 1;
  return t.map((ti) => {
    const x = ((ti - t[0]) / T) * m, k = Math.min(Math.floor(x), m - 1), f = x - k;
    return values[k] * (1 - f) + values[k + 1] * f;
  });
}

/** The three figures for one result, on the shared cursor; a measured lift's comparison, when
 * given, adds its joint angles and centre of pressure as dashed lines in the same colours. */
export function resultCharts(r: Result, hosts: { angles: HTMLElement; torques: HTMLElement; tma: HTMLElement; compression: HTMLElement }, onCursor: (t: number | null, i: number | null) => void, measured?: MeasuredComparison, beside?: Result): void {
  const tr = r.trajectory, n = tr.t.length;
  const limits = r.model.joint_torque_limits_Nm ?? {};
  const angleLines: LineSpec[] = JOINTS.map((j, k) => ({ key: j, label: j, values: tr.joint_angles_deg[j], color: COLORS[k] }));
  if (measured) {
    JOINTS.forEach((j, k) => angleLines.push({ key: `measured_${j}`, label: `measured ${j}`, values: onResultTime(r, measured.measured.joint_angles_deg[j]), color: COLORS[k], dash: [6, 4], width: 1.4 }));
  }
  if (beside) { // another prediction of the same lift (its samples are uniform in time, so on normalised time)
    JOINTS.forEach((j, k) => angleLines.push({ key: `beside_${j}`, label: `other prediction ${j}`, color: COLORS[k], dash: [1, 3], width: 1.4,
      values: onResultTime(r, beside.trajectory.joint_angles_deg[j]) }));
  }
  timeChart(hosts.angles, {
    key: "angles", title: (measured ? "Joint angles, dashed: measured" : "Joint angles") + (beside ? ", dotted: the other prediction" : ""), yLabel: "angle (°)", t: tr.t, onCursorTime: onCursor,
    lines: angleLines,
  });
  const torqueLines: LineSpec[] = JOINTS.map((j, k) => ({ key: j, label: j, values: tr.joint_torques_Nm[j], color: COLORS[k] }));
  // Limits as dashed lines in the joint's colour (drawn by a hook, toggled with the joint).
  const refLines: RefLine[] = JOINTS.flatMap((j) => (limits[j] ? [
    { value: limits[j][0], forKey: j, label: `${j}_min` }, { value: limits[j][1], forKey: j, label: `${j}_max` }] : []));
  timeChart(hosts.torques, { key: "torques", title: "Joint torques, dashed: the worker's strength limits", yLabel: "torque (N·m)", t: tr.t, lines: torqueLines, refLines, onCursorTime: onCursor });
  timeChart(hosts.tma, {
    key: "tma", title: "Balance: centre of pressure of body and box between heel and toe", yLabel: "x (m)", t: tr.t, digits: 3, onCursorTime: onCursor,
    lines: [
      ...(r.analysis?.balance?.cop_x_m?.length === n ? [{ key: "cop", label: "centre of pressure (balance)", values: r.analysis.balance.cop_x_m as number[], color: COLORS[2], width: 2 }] : []),
      { key: "tma", label: "seed TMA: body without the box", values: tr.tma, color: COLORS[0], width: 1.5 },
      { key: "heel", label: "heel", values: constant(n, r.model.heel_x), color: COLORS[6], dash: [6, 4], width: 1 },
      { key: "toe", label: "toe", values: constant(n, r.model.toe_x), color: COLORS[6], dash: [6, 4], width: 1 },
      ...(measured?.cop_vs_tma ? [{ key: "measured_cop", label: "measured COP", values: onResultTime(r, measured.cop_vs_tma.measured_cop_x_m), color: COLORS[1], dash: [3, 3], width: 1.5 }] : []),
    ],
  });
  const lb = r.analysis?.low_back as (NonNullable<Result["analysis"]>["low_back"] & { static_compression_N?: number[] }) | undefined;
  if (lb?.compression_N?.length === n) {
    const lines: LineSpec[] = [{ key: "dynamic", label: "dynamic", values: lb.compression_N, color: COLORS[1], width: 2 }];
    if (lb.static_compression_N?.length === n) lines.push({ key: "static", label: "static (same postures)", values: lb.static_compression_N, color: COLORS[5], dash: [6, 3] });
    timeChart(hosts.compression, {
      key: "compression", title: `L5/S1 compression, dashed: ${lb.action_limit_N ?? 3400} / ${lb.max_limit_N ?? 6400} N limits`, yLabel: "compression (N)", t: tr.t, digits: 0, onCursorTime: onCursor, lines,
      refLines: [{ value: lb.action_limit_N ?? 3400, label: "action_limit_N", color: "#8a5a00" }, { value: lb.max_limit_N ?? 6400, label: "max_limit_N", color: "#b3261e" }],
    });
    if (lb.dynamic_vs_static_note) hosts.compression.after(h("p", { class: "small muted", id: "compression-note" }, lb.dynamic_vs_static_note));
  } else {
    hosts.compression.append(h("p", { class: "muted pad" }, "No low-back analysis in this result."));
  }
}

/** Predicted − measured, per joint and segment angle (measure/compare.py). */
export function errorTable(c: MeasuredComparison): HTMLElement {
  const rows = (title: string, t: MeasuredComparison["joint_angles"]) => Object.entries(t.per_angle).map(([k, e]) =>
    h("tr", { "data-angle": `${title}:${k}` }, h("th", { scope: "row" }, `${title} ${k}`), h("td", {}, fmt(e.rmse, 1)),
      h("td", {}, e.correlation === null ? "—" : fmt(e.correlation, 2)), h("td", {}, fmt(e.start_error, 1)), h("td", {}, fmt(e.end_error, 1))));
  return h("table", { class: "data", id: "measured-errors" },
    h("caption", {}, `Prediction against the measurement on normalised time: mean RMSE ${fmt(c.joint_angles.mean_rmse_deg, 1)}° (joints), ${fmt(c.segment_angles.mean_rmse_deg, 1)}° (segments)`
      + (c.cop_vs_tma ? `; COP against predicted TMA ${fmt(c.cop_vs_tma.rmse_m * 100, 1, "cm")} RMSE` : "")),
    h("thead", {}, h("tr", {}, ...["angle", "RMSE (°)", "r", "start error (°)", "end error (°)"].map((x) => h("th", { scope: "col" }, x)))),
    h("tbody", {}, ...rows("joint", c.joint_angles), ...rows("segment", c.segment_angles)));
}

/** Why one lift has two NIOSH LIs: the prediction's and the recording's are read from each one's
 * own hand positions at the start and the end (analysis/niosh.py), which differ. */
export function liNote(r: Result, m: MeasuredComparison): HTMLElement | null {
  const p = r.analysis?.niosh, q = (m.measured_analysis as { niosh?: NonNullable<Result["analysis"]>["niosh"] } | undefined)?.niosh;
  if (!p || !q || p.LI == null || q.LI == null) return null;
  const at = (n: typeof p, e: "origin" | "destination") => `H ${fmt(n[e].H_cm, 1, "cm")}, V ${fmt(n[e].V_cm, 1, "cm")}`;
  const dH = Math.abs(p.origin.H_cm - q.origin.H_cm), dHe = Math.abs(p.destination.H_cm - q.destination.H_cm);
  const which = dH >= dHe ? "origin" : "destination";
  return h("p", { id: "measured-li-note" },
    `Two NIOSH lifting indices for one lift: the prediction's ${fmt(p.LI, 2)} and the recording's ${fmt(q.LI, 2)}. `
    + "Each is read from its own hands: "
    + `at the ${which === "origin" ? "start" : "end"} the predicted hands are at ${at(p, which)}, the recorded ones at ${at(q, which)}`
    + ` (start: predicted ${at(p, "origin")}, recorded ${at(q, "origin")}; end: predicted ${at(p, "destination")}, recorded ${at(q, "destination")}).`);
}

/** A result page; with `measurementId`, against that measured lift (and where it breaks the model);
 * with `besideId` too, another prediction of the same lift overlaid (dotted); `onTask` receives the
 * result's task (the form then holds it). */
export function renderResult(main: HTMLElement, id: string, measurementId?: string, besideId?: string,
                             onTask?: (task: Record<string, unknown>, name: string) => void): void {
  destroyAll();
  activeScene?.bridge.dispose();
  activeScene = null;
  clear(main);
  const title = h("h2", { id: "result-title" }, "Result");
  const status = h("p", { class: "muted", id: "result-status", "aria-live": "polite" }, "Loading the result…");
  const summary = h("div", { class: "summary card", id: "summary" });
  const verdictHost = h("div", { class: "overall-host", id: "overall-host" });
  const scene = h("div", { class: "scene card", id: "scene-host" });
  const downloads = h("div", { class: "downloads-host" });
  const hosts = {
    angles: h("div", { class: "chart", id: "chart-angles" }),
    torques: h("div", { class: "chart", id: "chart-torques" }),
    tma: h("div", { class: "chart", id: "chart-tma" }),
    compression: h("div", { class: "chart", id: "chart-compression" }),
  };
  const verdicts = h("ul", { class: "verdicts", id: "verdicts" });
  const strip = h("div", { class: "posture-host card", id: "posture-strip" });
  const measuredHost = h("div", { id: "measured-host" });
  const postureTitle = h("h3", { id: "postures-title" }, "Postures over the lift");
  main.append(h("section", { class: "result", "aria-labelledby": "result-title", "data-job": id },
    h("div", { class: "result-head" }, title, downloads), status,
    verdictHost,
    h("div", { class: "result-top" }, summary, scene),
    measuredHost,
    hosts.angles, hosts.torques, hosts.tma, hosts.compression,
    postureTitle, strip,
    h("h3", {}, "Every reading, worst first"), verdicts));

  void (async () => {
    let job: JobView, r: Result;
    try {
      job = await api.job(id);
      // a failed job (with or without the solver's last iterate stored as a result) reads as what
      // happened and why, with the NIOSH reading of the task's own hands: not as readings of a
      // motion that was not found
      if (job.status === "failed" || job.status === "cancelled" || (!job.has_result && job.status !== "succeeded")) {
        await showFailed(main, job, onTask);
        return;
      }
      r = await api.result(id);
    } catch (e) {
      status.textContent = `Could not load result ${id}: ${(e as Error).message}`;
      status.classList.add("error-text");
      return;
    }
    title.textContent = `Result: ${String(r.task.name ?? id)}`;
    onTask?.(r.task as Record<string, unknown>, `${String(r.task.name ?? "lift")} (job ${id.slice(0, 8)})`);
    status.textContent = `${r.trajectory.t.length} samples over ${fmt(r.trajectory.t[r.trajectory.t.length - 1], 2, "s")} · job ${id}`;
    await loadColumns(); // the bands that colour the summary are the tables' (GET /api/v1/columns)
    const outcome = (r.solver as { outcome?: string }).outcome;
    if (outcome && outcome !== "solved") {
      verdictHost.append(failureBlock(job.status, String((r.solver as { reason?: string }).reason ?? job.error ?? ""), outcome));
      title.textContent = `${verdictHost.querySelector("#failure-heading")?.textContent}: ${String(r.task.name ?? id)}`;
    }
    const verdict = overallVerdict(r, id, (job as { redesign_of?: string | null }).redesign_of);
    if (verdict) verdictHost.append(verdict);
    const offer = onTask ? squatOffer(r, onTask) : null;
    if (offer) verdictHost.append(offer);
    summary.append(summaryPanel(r));
    const niosh = r.analysis?.niosh as Niosh | undefined;
    // after the charts, before the postures: the blocks above keep their reserved sizes and places
    if (niosh?.origin) postureTitle.before(nioshTable(niosh, "the predicted hands (wrist path at the start and the end)"));
    downloads.append(await downloadLinks(id));
    let posture: PostureStrip | null = null;
    let lastSeek = 0;
    const onCursor = (t: number | null, i: number | null) => {
      posture?.highlight(i);
      if (t !== null && activeScene && performance.now() - lastSeek > 100) {
        lastSeek = performance.now();
        activeScene.bridge.seek(t);
      }
    };
    let measured: MeasuredComparison | undefined;
    let beside: Result | undefined;
    if (measurementId) {
      try {
        measured = await api.measurementCompare(measurementId, id);
        measuredHost.append(h("section", { class: "card", "aria-labelledby": "measured-title" },
          h("h3", { id: "measured-title" }, "Against the measured lift (dashed lines, grey figures)"),
          h("div", { class: "table-host" }, errorTable(measured)),
          liNote(r, measured),
          h("h4", {}, "The measured lift's own verdicts (inverse dynamics of the measured motion)"),
          h("ul", { class: "verdicts", id: "measured-verdicts" }, ...(measured.measured_analysis?.verdicts ?? []).map((v) => h("li", {}, v)))));
        if (besideId) {
          const [other, otherCmp] = await Promise.all([api.result(besideId), api.measurementCompare(measurementId, besideId)]);
          beside = other;
          const otherTable = errorTable(otherCmp);
          otherTable.id = "measured-errors-beside";
          measuredHost.append(h("section", { class: "card", "aria-labelledby": "beside-title" },
            h("h3", { id: "beside-title" }, `The other prediction (dotted): ${String(other.task.name ?? besideId)}`),
            h("div", { class: "table-host" }, otherTable)));
        }
        measuredHost.append(feasibilityCard(await api.measurementFeasibility(measurementId, id)));
      } catch (e) {
        measuredHost.append(h("p", { class: "error-text", id: "measured-error" }, `Could not compare with measurement ${measurementId}: ${(e as Error).message}`));
      }
    }
    resultCharts(r, hosts, onCursor, measured, beside);
    posture = postureStrip(strip, r, 8, measured?.measured.points ?? undefined);
    const said = (r.analysis?.verdicts as string[] | undefined) ?? [];
    verdicts.append(...(said.length ? said.map((v) => h("li", {}, v)) : [h("li", { class: "muted" }, "No verdicts in this result.")]));
    const links = (job as JobView & { links?: Record<string, string> }).links;
    const ghost = ghostFromHash();
    const desc = await fetchSceneDescription(id, ghost).catch(() => null); // without it: viser's own camera, no legend
    const sceneUrl = links?.scene ?? urls.scene(id);
    const shownUrl = ghost ? await ghostSceneUrl(id, ghost).catch(() => sceneUrl) : sceneUrl; // no pair link: the job alone
    activeScene = sceneEmbed(scene, shownUrl, (t) => {
      setCursorTime(t);
      const tt = r.trajectory.t;
      posture?.highlight(Math.round((t / tt[tt.length - 1]) * (tt.length - 1)));
    }, desc, ghostPicker(id, ghost));
    document.body.dataset.resultReady = id;
    if (measured) document.body.dataset.measuredReady = `${id}/${measurementId}`;
    window.scrollTo({ top: 0 });
  })();
}
