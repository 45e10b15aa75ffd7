// The show panel: load a show (an example, a TOML file or a command of several scenes),
// see its validation, and play, pause and scrub it on a timeline of its scenes. Scrubbing
// moves only the preview (ghost rings in the 3D view, GET /api/show/preview); releasing
// the scrubber moves the show's clock (POST /api/show/seek); Play resumes from there.

import { call, upload } from "./api.js";

const ACTIVE = ["playing", "rejoining"];

function el(tag, cls, text) {
  const e = document.createElement(tag);
  e.className = cls; e.textContent = text;
  return e;
}

const num = (v, digits = 2) => (v == null ? "–" : Number(v).toFixed(digits));

export class ShowPanel {
  constructor($, view, hooks) {
    Object.assign(this, { $, view, hooks, report: null, version: null, dragging: false, previewing: false });
    hooks.show = null; hooks.ghosts = 0;
    this.bind();
  }

  bind() {
    const $ = this.$;
    $("show-load-example").addEventListener("click", () => {
      const name = $("show-example").value;
      if (name) this.load(() => call("POST", "/api/show", { example: name }), `example ${name}`);
    });
    $("show-file").addEventListener("change", async (e) => {
      const file = e.target.files[0];
      if (!file) return;
      const text = await file.text(), name = file.name.replace(/\.toml$/i, "");
      e.target.value = "";
      this.load(() => upload(`/api/show?name=${encodeURIComponent(name)}`, text, "application/toml"), file.name);
    });
    $("show-command-form").addEventListener("submit", (e) => {
      e.preventDefault();
      const text = $("show-command").value.trim();
      if (text) this.load(() => call("POST", "/api/show", { command: text }), "the command");
    });
    $("show-play").addEventListener("click", () => this.act("/api/show/play"));
    $("show-pause").addEventListener("click", () => this.act("/api/show/pause"));
    const scrub = $("show-scrub");
    scrub.addEventListener("input", () => { this.dragging = true; this.setTime(Number(scrub.value)); this.preview(Number(scrub.value)); });
    scrub.addEventListener("change", async () => {
      await this.act("/api/show/seek", { t: Number(scrub.value) });
      this.dragging = false;
      this.preview(Number(scrub.value));
    });
  }

  async start() {
    const names = (await call("GET", "/api/shows")).examples;
    this.$("show-example").replaceChildren(...names.map((n) => new Option(n, n)));
    this.$("show-example-line").hidden = !names.length;
    try { this.render(await call("GET", "/api/show")); } catch { /* no show loaded yet */ }
  }

  async load(request, what) {
    const $ = this.$;
    $("show-error").textContent = ""; $("show-summary").textContent = `planning ${what}…`;
    $("show-summary").dataset.valid = "";
    try { this.render(await request()); } catch (error) {
      $("show-summary").textContent = this.report ? this.summary(this.report) : "";
      $("show-summary").dataset.valid = this.report ? String(this.report.valid) : "";
      $("show-error").textContent = String(error.message || error);
    }
  }

  async act(path, body) {
    this.$("show-error").textContent = "";
    try { this.onShow((await call("POST", path, body)).show); } catch (error) { this.$("show-error").textContent = String(error.message || error); }
  }

  summary(r) {
    const head = r.valid ? "valid" : `NOT valid: ${r.problems.join("; ")}`;
    return `${r.name}: ${head} · closest pair ${num(r.min_distance_m)} m (r_min ${r.limits.r_min_m} m) · `
      + `fastest ${num(r.max_speed_mps)} m/s (v_max ${r.limits.v_max_mps} m/s) · ${num(r.duration_s, 1)} s · `
      + `${r.scenes.length} scenes · ${r.drones} drones · planned in ${num(r.planning_s + r.validation_s)} s`
      + (r.notes ? ` · ${r.notes.join("; ")}` : "");
  }

  render(report) {
    const $ = this.$;
    this.report = report; this.version = report.show.version;
    $("show-summary").textContent = this.summary(report);
    $("show-summary").dataset.valid = String(report.valid);
    $("show-timeline").hidden = false;
    $("show-scrub").max = String(report.duration_s);
    $("show-play").disabled = !report.valid;
    $("show-scenes").replaceChildren(...report.scenes.map((s) => {
      const seg = el("div", "scene", String(s.scene));
      seg.style.flexGrow = String(Math.max(s.end_s - s.start_s, 1e-3));
      seg.title = `scene ${s.scene}, ${num(s.start_s, 1)}–${num(s.end_s, 1)} s: ${s.command}`;
      seg.dataset.scene = s.scene;
      return seg;
    }));
    this.onShow(report.show);
    this.preview(report.show.t);
  }

  // Ghost rings at the planned formation at t (one request in flight; the latest wins).
  async preview(t) {
    if (this.previewing) { this.pendingPreview = t; return; }
    this.previewing = true;
    try {
      const p = await call("GET", `/api/show/preview?t=${t}`);
      if (!ACTIVE.includes(this.hooks.show?.status)) { this.view.ghosts = p.positions; this.hooks.ghosts = p.positions.length; this.hooks.previewT = p.t; }
    } catch { /* the show went away */ }
    this.previewing = false;
    if (this.pendingPreview != null) { const next = this.pendingPreview; this.pendingPreview = null; this.preview(next); }
  }

  setTime(t) {
    const d = this.report ? this.report.duration_s : 1;
    this.$("show-time").textContent = `${num(t, 1)} / ${num(d, 1)} s`;
    this.$("show-cursor").style.left = `${(100 * Math.min(t, d)) / d}%`;
    const scene = this.report?.scenes.find((s) => t < s.end_s - 1e-9) || this.report?.scenes.at(-1);
    for (const seg of this.$("show-scenes").children) seg.classList.toggle("current", scene && Number(seg.dataset.scene) === scene.scene);
  }

  // The show's state from a stream frame (or a reply): clock, status, buttons.
  onShow(show) {
    const was = this.hooks.show;
    this.hooks.show = show;
    if (!show) return;
    if (show.version !== this.version) { this.version = show.version; call("GET", "/api/show").then((r) => this.render(r)).catch(() => {}); return; }
    const $ = this.$, active = ACTIVE.includes(show.status);
    $("show-state").textContent = show.message; $("show-state").dataset.status = show.status;
    $("show-play").hidden = active; $("show-pause").hidden = !active;
    if (!this.dragging) { $("show-scrub").value = String(show.t); this.setTime(show.t); }
    if (active) { this.view.ghosts = null; this.hooks.ghosts = 0; } else if (was && ACTIVE.includes(was.status)) this.preview(show.t);
  }
}
