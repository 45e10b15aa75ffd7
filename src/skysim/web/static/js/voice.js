// Push-to-talk beside the command box. Hold the microphone button (or Space on it) while
// speaking; on release the recording (16 kHz mono WAV made in the page, audio.js) goes to
// POST /api/voice. A confident transcript goes into the command box with its confidence and
// flies only on Send, or at once when "fly on release" is ticked; one below the server's
// min_confidence is shown but not flown, with a did-you-mean to pick when there is one.
// window.skysim.voice tells tests (and the curious) what happened last.

import { call, upload } from "./api.js";
import { Recorder, micMessage } from "./audio.js";

const MIN_SECONDS = 0.3;

export class PushToTalk {
  // els: { button, input, fly (checkbox), status }; send(text, source) flies a command;
  // limits: the settings' voice section ({ max_seconds, max_bytes, min_confidence }).
  constructor(els, send, hooks) {
    Object.assign(this, els);
    this.sendCommand = send;
    this.limits = { max_seconds: 30, max_bytes: 2 * 1024 * 1024 };
    this.hooks = hooks.voice = { state: "idle", last: null, error: "", spoken: "" };
    this.#bind();
  }

  #bind() {
    const b = this.button;
    b.addEventListener("pointerdown", (e) => {
      if (e.button !== 0) return;
      b.setPointerCapture(e.pointerId); // the release lands here even off the button
      this.press();
    });
    for (const type of ["pointerup", "pointercancel"]) b.addEventListener(type, () => this.release());
    b.addEventListener("keydown", (e) => {
      if ((e.key === " " || e.key === "Enter") && !e.repeat) { e.preventDefault(); this.press(); }
    });
    b.addEventListener("keyup", (e) => { if (e.key === " " || e.key === "Enter") this.release(); });
    b.addEventListener("contextmenu", (e) => e.preventDefault()); // long press on touch screens
  }

  #state(state, message, kind = "") {
    this.hooks.state = state;
    this.button.dataset.state = state;
    this.button.setAttribute("aria-pressed", String(state === "recording"));
    if (message !== undefined) this.#show(message, kind);
  }

  #show(message, kind, suggestion) {
    const line = document.createElement("span");
    line.textContent = message;
    this.status.replaceChildren(line);
    this.status.dataset.kind = kind;
    if (suggestion) {
      const pick = document.createElement("button");
      pick.type = "button"; pick.id = "voice-suggestion"; pick.textContent = `did you mean “${suggestion}”?`;
      pick.addEventListener("click", () => { this.input.value = suggestion; this.input.focus(); });
      this.status.append(" ", pick);
    }
    if (kind === "error") this.hooks.error = message;
  }

  press() {
    if (this.hooks.state !== "idle") return;
    this.#state("starting", "opening the microphone…");
    call("POST", "/api/voice/warm").catch(() => {}); // the transcriber starts while you talk
    this.recorder = new Recorder();
    this.started = this.recorder.start().then(() => {
      this.hooks.method = this.recorder.method;
      this.#state("recording", "listening… release to send");
      const limit = this.limits.max_seconds - 0.5;
      this.timer = setTimeout(() => this.release(`stopped at the ${limit.toFixed(1)} s limit`), limit * 1000);
      return true;
    }, (error) => {
      this.#state("idle", micMessage(error), "error");
      return false;
    });
  }

  async release(why = "") {
    if (this.hooks.state !== "starting" && this.hooks.state !== "recording") return;
    if (!(await this.started) || this.hooks.state !== "recording") return;
    clearTimeout(this.timer);
    this.#state("sending");
    const { wav, seconds } = await this.recorder.stop();
    Object.assign(this.hooks, { seconds, bytes: wav.byteLength });
    if (seconds < MIN_SECONDS) {
      this.#state("idle", "too short: hold the button while you speak", "error");
      return;
    }
    this.#show(`${why ? why + " · " : ""}transcribing ${seconds.toFixed(1)} s…`, "busy");
    try {
      this.#heard(await upload("/api/voice", wav, "audio/wav"));
    } catch (error) {
      this.#show(`not heard: ${error.message}`, "error");
    }
    this.#state("idle");
  }

  // The spoken command was sent (Send, or fly on release): say so instead of "check it".
  sent(text) {
    const last = this.hooks.last;
    if (last && text === this.hooks.spoken) {
      this.#show(`sent what you said (confidence ${Math.round(last.confidence * 100)} %)`, "ok");
    }
  }

  #heard(reply) {
    this.hooks.last = reply;
    const sure = `confidence ${Math.round(reply.confidence * 100)} %`;
    const by = `${reply.transcriber}, ${reply.latency_s.toFixed(2)} s`;
    this.status.dataset.confidence = reply.confidence;
    if (!reply.understood) {
      const heard = reply.transcript ? `heard “${reply.transcript}”` : "heard nothing";
      this.#show(`${heard} (${sure}, ${by}): ${reply.reason}`, "unsure", reply.did_you_mean);
      return;
    }
    this.input.value = this.hooks.spoken = reply.command;
    if (this.fly.checked) {
      this.sendCommand(reply.command, "voice");
    } else {
      this.#show(`heard (${sure}, ${by}): check it, then Send to fly`, "ok");
      this.input.focus();
    }
  }
}
