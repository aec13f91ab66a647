// The compare view's 3D: the first result played with another compared result drawn translucent
// in the same scene (GET /jobs/{id}/compare-scene.viser?ghost=..., backend/liftsim/scene/ghost.py),
// embedded as in the result view (embed.ts, ghost_picker.ts), with a caption saying which is which.
// With more than two results, a picker chooses which of the others is the ghost.
import { api } from "../api/client";
import { clear, h } from "../dom";
import { fetchSceneDescription } from "./describe";
import { sceneEmbed, type SceneEmbed } from "./embed";
import { ghostSceneUrl } from "./ghost_picker";

/** The live 3D of the compare view: seeks whichever embed is current (the picker replaces it). */
export interface CompareScene {
  seek(t_s: number): void;
}

const short = (id: string) => id.slice(0, 6);

function caption(base: { id: string; name: string }, ghost: { id: string; name: string }, ids: string[]): HTMLElement {
  const who = (r: { id: string; name: string }, role: string) => h("span", { class: `scene-${role}`, "data-role": role, "data-job": r.id },
    `“${r.name}” (#${ids.indexOf(r.id) + 1}, ${short(r.id)})`);
  return h("p", { class: "small scene-caption", id: "compare-scene-caption", style: "margin: 4px 8px" },
    "Solid, joints coloured by torque: ", who(base, "base"), ". Translucent orange ghost: ", who(ghost, "ghost"), ".");
}

/** Embed the 3D of `ids[0]` with `ids[ghostIndex]` as its ghost into `host`; `onTime` gets the
 * playback time (s, of the first result). Without the scene description or the first job (e.g. a
 * job that does not exist), the host says why and no player is embedded. */
export function compareScene(host: HTMLElement, ids: string[], onTime: (t_s: number) => void, ghostIndex = 1): CompareScene {
  let embed: SceneEmbed | null = null;
  const show = async (k: number) => {
    const [base, ghost] = [ids[0], ids[k]];
    clear(host);
    host.append(h("p", { class: "muted pad", id: "compare-scene-status" }, "Loading the 3D scene…"));
    let job, desc;
    try {
      [job, desc] = await Promise.all([api.job(base), fetchSceneDescription(base, ghost)]);
    } catch (e) {
      clear(host);
      host.append(h("p", { class: "muted pad", id: "compare-scene-status" }, `No 3D comparison: ${(e as Error).message}`));
      return;
    }
    const picker = ids.length > 2
      ? h("select", { id: "compare-ghost-select", "aria-label": "Which compared result is the ghost" },
        ...ids.slice(1).map((id, j) => h("option", { value: String(j + 1), selected: j + 1 === k }, `Ghost: #${j + 2} (${short(id)})`)))
      : null;
    picker?.addEventListener("change", () => void show(Number(picker.value)));
    let sceneUrl: string;
    try {
      sceneUrl = await ghostSceneUrl(base, ghost);
    } catch (e) {
      clear(host);
      host.append(h("p", { class: "muted pad", id: "compare-scene-status" }, `No 3D comparison: ${(e as Error).message}`));
      return;
    }
    embed = sceneEmbed(host, sceneUrl, onTime, desc, picker ?? undefined);
    host.prepend(caption({ id: base, name: String(job.task?.name ?? base) }, { id: ghost, name: desc.ghost?.label ?? ghost }, ids));
    document.body.dataset.compareSceneReady = `${base},${ghost}`;
  };
  void show(ghostIndex);
  return { seek: (t_s) => embed?.bridge.seek(t_s) };
}
