// The ground station page: wires the API (api.js) to the 3D view, the command box, the
// controls, the drawing pad and the plots. window.skysim exposes a frame counter for tests.

import { call, stream } from "./api.js";
import { View3D } from "./view3d.js";
import { TimePlot, drawLatency } from "./plots.js";
import { DrawPad } from "./draw.js";
import { renderCurrent, renderHistory } from "./commands.js";
import { PushToTalk } from "./voice.js";
import { ShowPanel } from "./show.js";

const $ = (id) => document.getElementById(id);
const view = new View3D($("view3d"));
const pad = new DrawPad($("draw"), (points) => {
  $("draw-count").textContent = `${points.length} points`;
  panelsDirty = true;
});
const hooks = (window.skysim = { frames: 0, fps: 0, frame: null, settings: null });
const talk = new PushToTalk({ button: $("mic"), input: $("command-input"), fly: $("fly-on-release"),
  status: $("voice-status") }, (text, source) => sendCommand(text, source), hooks);
const shows = new ShowPanel($, view, hooks);
let log = [], sent = [], recall = 0, plots = null, panelsDirty = true, current = null;

function showError(error) { $("error").textContent = error ? String(error.message || error) : ""; }

async function act(method, path, body) {
  try { showError(""); return await call(method, path, body); } catch (error) { showError(error); return null; }
}

function fillSelect(select, names, value) {
  select.replaceChildren(...names.map((name) => new Option(name, name, false, name === value)));
}

function applySettings(s) {
  hooks.settings = s;
  if (s.voice) talk.limits = s.voice;
  fillSelect($("planner"), s.planners, s.planner);
  fillSelect($("filter"), s.filters, s.filter);
  fillSelect($("backend"), s.backends, s.backend);
  $("drones").value = s.drones; $("drones").max = s.max_drones;
  $("model-label").hidden = !s.has_model || s.planner === "offline"; $("model").value = s.model || "";
  $("pause").textContent = s.paused ? "Resume" : "Pause";
  const scale = String(s.time_scale);
  if (![...$("time-scale").options].some((o) => o.value === scale)) $("time-scale").add(new Option(`${scale}×`, scale));
  $("time-scale").value = scale;
  view.fence = s.geofence; view.rMin = s.limits.r_min_m; pad.half = s.geofence.upper[0];
  const L = s.limits;
  plots = hooks.plots = plots || {
    dmin: new TimePlot($("plot-dmin"), "d_min (m)", [{ key: "d", color: "#7fd1ff", label: "d_min" }],
      [{ value: L.r_min_m, color: "#ffd166", label: `r_min ${L.r_min_m} m` },
        { value: L.collision_distance_m, color: "#ff7b72", label: `collision ${L.collision_distance_m} m` }]),
    speed: new TimePlot($("plot-speed"), "speed (m/s)",
      [{ key: "max", color: "#ff9f6b", label: "max" }, { key: "mean", color: "#98c379", label: "mean" }],
      [{ value: L.v_max_mps, color: "#ffd166", label: `v_max ${L.v_max_mps} m/s` }]),
  };
}

function renderLog(entries) {
  log = entries;
  renderHistory($("history"), entries);
  current = renderCurrent($("current"), entries);
}

function onFrame(frame) {
  if (frame.type !== "state") { if (frame.type === "error") showError(frame.error); return; }
  hooks.frame = frame;
  panelsDirty = true;
  view.setSwarm(frame.positions);
  pad.drones = frame.positions;
  if (frame.goals) view.goals = frame.goals;
  view.ahead = frame.ahead || null; hooks.ahead = view.ahead ? view.ahead.length : 0;
  shows.onShow(frame.show);
  if (frame.log) renderLog(frame.log);
  const st = frame.stats || {};
  $("hud-t").textContent = frame.t.toFixed(1);
  $("hud-n").textContent = frame.n;
  $("hud-dmin").textContent = st.d_min_m == null ? "–" : st.d_min_m.toFixed(2);
  $("hud-vmax").textContent = st.speed_max_mps == null ? "–" : st.speed_max_mps.toFixed(2);
  $("hud-filter").textContent = frame.filter;
  if (hooks.settings && (frame.n !== hooks.settings.drones || frame.filter !== hooks.settings.filter)) {
    hooks.settings.drones = frame.n; hooks.settings.filter = frame.filter; // changed elsewhere
    call("GET", "/api/settings").then(applySettings).catch(showError);
  }
  const last = log[log.length - 1];
  const words = frame.status === "planning" ? "planning… holding last goals"
    : frame.status === "confirming" ? "awaiting confirmation… holding last goals"
      : frame.show && (frame.status === "show" || (frame.status === "holding" && frame.show.status === "paused"))
        ? `show: ${frame.show.message}`
        : frame.status === "holding" && last ? last.message : frame.status;
  $("status").textContent = words; $("status").dataset.status = frame.status;
  if (plots) {
    plots.dmin.add(frame.t, { d: st.d_min_m });
    plots.speed.add(frame.t, { max: st.speed_max_mps, mean: st.speed_mean_mps });
  }
}

function render(now) {
  hooks.frames += 1;
  hooks.times = (hooks.times || []).filter((t) => t > now - 1000).concat(now);
  hooks.fps = hooks.times.length;
  view.show = { goals: $("show-goals").checked, trails: $("show-trails").checked, radius: $("show-radius").checked,
    ahead: $("show-ahead").checked };
  const t0 = performance.now();
  view.draw();
  const t1 = performance.now();
  if (panelsDirty) { // the side panels change only when data arrives (20 Hz) or on a click
    panelsDirty = false;
    pad.draw();
    if (plots) { plots.dmin.draw(); plots.speed.draw(); drawLatency($("plot-latency"), log); }
  }
  const t2 = performance.now();
  hooks.timing = { view_ms: t1 - t0, panels_ms: t2 - t1 }; // last frame's draw cost
  if (hooks.frames % 15 === 0) {
    $("fps").textContent = hooks.fps;
    adaptResolution();
  }
  requestAnimationFrame(render);
}

// Dynamic resolution: render the 3D view at a lower backing-store scale while the frame
// rate is below 30 fps (software-rendered browsers, big swarms), back up above 50.
function adaptResolution() {
  const r = view.resolution;
  if (hooks.fps < 30 && r > 0.5) view.resolution = Math.max(0.5, r - 0.1);
  else if (hooks.fps > 50 && r < 1) view.resolution = Math.min(1, r + 0.1);
  hooks.resolution = view.resolution;
}

async function changeSettings(change) {
  const s = await act("PATCH", "/api/settings", change);
  if (s) applySettings(s); else applySettings(await call("GET", "/api/settings"));
}

// Fly ``text``: typed, or ("voice") a transcript the person sent or let fly on release.
async function sendCommand(text, source = "text") {
  sent.push(text); recall = sent.length;
  if (await act("POST", "/api/command", { text, source })) {
    $("command-input").value = "";
    if (source === "voice") talk.sent(text);
  }
}

function bind() {
  $("command-form").addEventListener("submit", async (e) => {
    e.preventDefault();
    const text = $("command-input").value.trim();
    if (text) await sendCommand(text, text === hooks.voice.spoken ? "voice" : "text");
  });
  $("command-input").addEventListener("keydown", (e) => {
    if (e.key !== "ArrowUp" && e.key !== "ArrowDown") return;
    recall = Math.max(0, Math.min(sent.length, recall + (e.key === "ArrowUp" ? -1 : 1)));
    $("command-input").value = sent[recall] || "";
  });
  for (const key of ["planner", "filter", "backend"]) {
    $(key).addEventListener("change", (e) => changeSettings({ [key]: e.target.value }));
  }
  $("model").addEventListener("change", (e) => changeSettings({ model: e.target.value }));
  $("drones").addEventListener("change", (e) => changeSettings({ drones: Number(e.target.value) }));
  $("time-scale").addEventListener("change", (e) => changeSettings({ time_scale: Number(e.target.value) }));
  $("pause").addEventListener("click", () => changeSettings({ paused: !hooks.settings.paused }));
  $("reset").addEventListener("click", () => act("POST", "/api/reset"));
  $("stop-all").addEventListener("click", () => act("POST", "/api/stop"));
  for (const [id, fly] of [["confirm-fly", true], ["confirm-cancel", false]]) {
    $(id).addEventListener("click", () => current && act("POST", "/api/confirm", { id: current.id, fly }));
  }
  $("draw-undo").addEventListener("click", () => pad.undo());
  $("draw-clear").addEventListener("click", () => pad.clear());
  $("draw-send").addEventListener("click", async () => {
    if (pad.points.length && (await act("POST", "/api/pattern", { points: pad.points }))) pad.clear();
  });
  $("draw-height").addEventListener("input", (e) => {
    $("draw-height-value").textContent = Number(e.target.value).toFixed(1);
  });
}

bind();
applySettings(await call("GET", "/api/settings"));
shows.start().catch(showError);
stream(onFrame, (up) => { if (!up) $("status").textContent = "reconnecting…"; });
requestAnimationFrame(render);
