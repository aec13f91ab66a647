// The 3D scene's description (GET /jobs/{id}/scene.json, backend/liftsim/scene/describe.py):
// its nodes, the side and oblique cameras, and the torque-share colour legend. The recording
// opens on the side camera; the view toggle reloads viser's client with the other camera in its
// `initialCamera*` URL parameters (viser client/src/App.tsx), which take priority over the file's.
import { API, apiKey } from "../api/client";
import { h } from "../dom";

export interface SceneCamera {
  position: [number, number, number];
  look_at: [number, number, number];
  up: [number, number, number];
  fov_deg: number;
}

export interface SceneDescription {
  nodes: Record<string, { role: string; kind: string; [k: string]: unknown }>;
  surfaces: Record<"start" | "end", { kind: string; height_m: number; x_m: number; obstacle?: boolean }>;
  cameras: { default: string; side: SceneCamera; oblique: SceneCamera };
  envelope: { x_min: number; x_max: number; z_min: number; z_max: number };
  legend: { title: string; swatches: { share: number; rgb: [number, number, number] }[] };
  ghost: { label: string } | null;
}

export async function fetchSceneDescription(jobId: string, ghost?: string): Promise<SceneDescription> {
  const q = ghost ? `?ghost=${encodeURIComponent(ghost)}` : "";
  const key = apiKey();
  const res = await fetch(`${API}/jobs/${encodeURIComponent(jobId)}/scene.json${q}`, { headers: key ? { "X-API-Key": key } : {} });
  if (!res.ok) throw new Error(`scene.json: HTTP ${res.status}`);
  return (await res.json()) as SceneDescription;
}

const vec = (v: number[]) => v.map((x) => x.toFixed(3)).join(",");

/** viser's client playing `sceneUrl` from `camera` (world coordinates, z up). */
export function viewerUrl(sceneUrl: string, camera?: SceneCamera): string {
  let url = `/viser/?playbackPath=${encodeURIComponent(sceneUrl)}&hideViserLogo`;
  if (camera) {
    url += `&initialCameraPosition=${vec(camera.position)}&initialCameraLookAt=${vec(camera.look_at)}`
      + `&initialCameraUp=${vec(camera.up)}&initialCameraFov=${(camera.fov_deg * Math.PI / 180).toFixed(4)}`;
  }
  return url;
}

/** The joint-colour legend: one swatch per 10 % of the limit. */
export function sceneLegend(d: SceneDescription): HTMLElement {
  const sw = d.legend.swatches;
  const rgb = (c: number[]) => `rgb(${c[0]}, ${c[1]}, ${c[2]})`;
  const surf = (k: "start" | "end") => {
    const s = d.surfaces[k];
    if (s.kind === "floor") return "floor";
    // drawn where the box rests; the problem keeps box and body out of it only when it is an obstacle
    return `${s.kind} at ${Math.round(s.height_m * 100)} cm${s.obstacle === false ? " (drawn, not an obstacle)" : ""}`;
  };
  return h("div", { class: "scene-legend", id: "scene-legend" },
    h("span", { class: "legend-title", title: d.legend.title }, "Joint torque, share of limit:"),
    h("span", { class: "legend-scale" }, ...sw.map((s) => h("span", {
      class: "swatch", style: `background:${rgb(s.rgb)}`, "data-share": String(s.share), "data-rgb": s.rgb.join(","),
      title: `${Math.round(s.share * 100)} %`,
    }))),
    h("span", { class: "small" }, "0 → 100 %"),
    h("span", { class: "small muted", id: "scene-surfaces" }, `Box: ${surf("start")} → ${surf("end")}; red disc: body COM on the floor; purple: wrist path`),
    d.ghost ? h("span", { class: "small muted", id: "scene-ghost" }, `Orange ghost: ${d.ghost.label}`) : null);
}
