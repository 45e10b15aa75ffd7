// The command history and the current command: its planner, its read-back ("read back:
// ..." — what will fly, in words), its steps with the current one highlighted, and the
// Confirm / Cancel buttons while a local model's plan awaits a person's yes.

const READ_BACK = "read back: ";

function el(tag, cls, text) {
  const e = document.createElement(tag);
  e.className = cls; e.textContent = text;
  return e;
}

export function seconds(s) { return s < 1 ? `${(s * 1e3).toFixed(1)} ms` : `${s.toFixed(1)} s`; }

// "step 2/3: form a circle" for the current step of a command of several, else "".
export function stepLine(c) {
  if (!c.steps || !c.steps.length || c.step == null) return "";
  return `step ${c.step + 1}/${c.steps.length}: ${c.steps[c.step].command}`;
}

function stepList(c) {
  const ol = el("ol", "steps", "");
  ol.append(...c.steps.map((s, k) => {
    const li = el("li", k === c.step ? "current" : "", `${s.command} · ${s.status}`);
    li.dataset.stepStatus = s.status;
    if (s.read_back) li.title = s.read_back;
    return li;
  }));
  return ol;
}

function entry(c) {
  const li = document.createElement("li");
  li.dataset.id = c.id; li.dataset.status = c.status;
  const latency = c.latency_s == null ? "" : ` · ${seconds(c.latency_s)}`;
  const meta = el("div", "meta", `${latency} · t = ${c.submitted_s.toFixed(1)} s`);
  meta.prepend(el("span", c.planner ? "planner" : "", c.planner || c.source));
  if (c.source === "voice") meta.append(el("span", "spoken", " · spoken"));
  const parts = [el("div", "text", c.text), meta];
  if (c.read_back) parts.push(el("div", "readback", c.read_back));
  if (c.steps && c.steps.length) parts.push(el("div", "step", stepLine(c)), stepList(c));
  parts.push(...c.notes.filter((n) => n !== c.read_back).map((n) => el("div", "meta", `note: ${n}`)),
    ...c.warnings.map((w) => el("div", "warn", `warning: ${w}`)));
  const outcome = el("div", "outcome", c.message);
  outcome.dataset.status = c.status;
  li.append(...parts, outcome);
  return li;
}

export function renderHistory(list, entries) {
  list.replaceChildren(...entries.slice(-30).map(entry));
  list.scrollTop = list.scrollHeight;
}

// The newest command (not a "stop all"), shown above the history; returns it (or null).
export function renderCurrent(box, entries) {
  const c = [...entries].reverse().find((e) => e.source !== "control") || null;
  box.hidden = !c;
  if (!c) return null;
  box.dataset.status = c.status; box.dataset.id = c.id;
  const $ = (id) => box.querySelector(`#${id}`);
  $("current-planner").textContent = c.planner || c.source;
  $("current-text").textContent = c.text;
  const said = c.read_back || "";
  $("current-readback").textContent = said.startsWith(READ_BACK) || !said ? said : `read back: ${said}`;
  $("current-readback").hidden = !said;
  $("current-step").textContent = stepLine(c);
  $("confirm-box").hidden = c.status !== "awaiting_confirmation";
  return c;
}
