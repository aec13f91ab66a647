// "Ghost" picker of the result view: another succeeded job drawn translucent in the same 3D scene
// (GET /jobs/{id}/compare-scene.viser?ghost=..., backend/liftsim/scene/ghost.py). The choice lives
// in the hash, #/jobs/{id}/ghost/{other}, so a compare link can be shared.
import { api } from "../api/client";
import { h } from "../dom";

export function ghostFromHash(): string | undefined {
  const m = /\/ghost\/([^/?#]+)/.exec(location.hash);
  return m ? decodeURIComponent(m[1]) : undefined;
}

/** The compare scene's URL (this job with the ghost), signed by the API for that pair only: a job's
 * own scene token does not open a ghost (GET /jobs/{id}/compare-scene-link). */
export async function ghostSceneUrl(jobId: string, ghost: string): Promise<string> {
  return (await api.compareSceneLink(jobId, ghost)).scene;
}

export function ghostPicker(jobId: string, current: string | undefined): HTMLElement {
  const sel = h("select", { id: "scene-ghost-select", "aria-label": "Show another result as a ghost" },
    h("option", { value: "" }, "Ghost: none"));
  if (current) sel.append(h("option", { value: current, selected: true }, `Ghost: ${current.slice(0, 8)}`));
  void api.jobs(50).then((jobs) => {
    for (const j of jobs) {
      if (j.id === jobId || j.id === current || j.status !== "succeeded") continue;
      const name = String((j.task as { name?: unknown } | undefined)?.name ?? "");
      sel.append(h("option", { value: j.id }, `Ghost: ${name || j.id.slice(0, 8)} (${j.id.slice(0, 8)})`));
    }
  }).catch(() => undefined);
  sel.addEventListener("change", () => {
    location.hash = `#/jobs/${encodeURIComponent(jobId)}${sel.value ? `/ghost/${encodeURIComponent(sel.value)}` : ""}`;
  });
  return sel;
}
