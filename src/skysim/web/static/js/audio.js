// Microphone capture for push-to-talk, all in the page: getUserMedia, an AudioWorklet (a
// ScriptProcessor where there is none), downsampling to 16 kHz mono and WAV encoding.

export const RATE = 16000;

// A microphone that cannot be used, with a message for the person (one line).
export class MicError extends Error {}

export function micMessage(error) {
  const name = error && error.name;
  if (error instanceof MicError) return error.message;
  if (name === "NotAllowedError" || name === "SecurityError") {
    return "microphone access denied: allow the microphone for this page in the browser's site settings, then try again";
  }
  if (name === "NotFoundError" || name === "OverconstrainedError") return "no microphone found: plug one in, then try again";
  if (name === "NotReadableError") return "the microphone could not be opened (in use by another program?)";
  return `microphone unavailable: ${error && error.message ? error.message : error}`;
}

// samples: Float32Array at fromRate Hz -> Float32Array at toRate Hz. Downsampling averages
// each output period's input samples (a box low-pass against aliasing); upsampling is linear.
export function resample(samples, fromRate, toRate = RATE) {
  const ratio = fromRate / toRate;
  const n = Math.floor(samples.length / ratio);
  const out = new Float32Array(n);
  for (let i = 0; i < n; i++) {
    if (ratio <= 1) {
      const x = i * ratio, k = Math.floor(x), f = x - k;
      out[i] = samples[k] * (1 - f) + (k + 1 < samples.length ? samples[k + 1] : samples[k]) * f;
      continue;
    }
    const a = Math.floor(i * ratio), b = Math.min(samples.length, Math.floor((i + 1) * ratio));
    let sum = 0;
    for (let k = a; k < b; k++) sum += samples[k];
    out[i] = b > a ? sum / (b - a) : 0;
  }
  return out;
}

// samples: Float32Array in [-1, 1] -> a 16-bit PCM mono WAV file (ArrayBuffer).
export function encodeWav(samples, rate = RATE) {
  const buffer = new ArrayBuffer(44 + 2 * samples.length);
  const view = new DataView(buffer);
  const text = (at, s) => { for (let i = 0; i < s.length; i++) view.setUint8(at + i, s.charCodeAt(i)); };
  text(0, "RIFF"); view.setUint32(4, 36 + 2 * samples.length, true); text(8, "WAVE");
  text(12, "fmt "); view.setUint32(16, 16, true); view.setUint16(20, 1, true); view.setUint16(22, 1, true);
  view.setUint32(24, rate, true); view.setUint32(28, 2 * rate, true);
  view.setUint16(32, 2, true); view.setUint16(34, 16, true);
  text(36, "data"); view.setUint32(40, 2 * samples.length, true);
  for (let i = 0; i < samples.length; i++) {
    const s = Math.max(-1, Math.min(1, samples[i]));
    view.setInt16(44 + 2 * i, s < 0 ? s * 0x8000 : s * 0x7fff, true);
  }
  return buffer;
}

function concat(chunks) {
  const out = new Float32Array(chunks.reduce((n, c) => n + c.length, 0));
  let at = 0;
  for (const c of chunks) { out.set(c, at); at += c.length; }
  return out;
}

// One recording: start() opens the microphone, stop() closes it and returns
// { wav: ArrayBuffer (16 kHz mono), seconds }.
export class Recorder {
  async start() {
    if (!navigator.mediaDevices || !navigator.mediaDevices.getUserMedia) {
      throw new MicError("microphone unavailable: browsers allow it only on https:// pages or http://127.0.0.1 / localhost");
    }
    this.chunks = [];
    this.stream = await navigator.mediaDevices.getUserMedia({
      audio: { channelCount: 1, echoCancellation: false, noiseSuppression: false, autoGainControl: false },
    });
    try {
      this.context = new AudioContext();
      const source = this.context.createMediaStreamSource(this.stream);
      this.node = await this.#capture();
      source.connect(this.node);
      this.node.connect(this.context.destination); // pulls the graph; the node outputs silence
      this.method = this.context.audioWorklet ? "AudioWorklet" : "ScriptProcessor";
    } catch (error) {
      this.#close();
      throw error;
    }
  }

  async #capture() {
    const push = (samples) => this.chunks.push(samples);
    if (this.context.audioWorklet && typeof AudioWorkletNode !== "undefined") {
      await this.context.audioWorklet.addModule("/static/js/pcm-worklet.js");
      const node = new AudioWorkletNode(this.context, "skysim-pcm");
      node.port.onmessage = (event) => push(event.data);
      return node;
    }
    const node = this.context.createScriptProcessor(4096, 1, 1);
    node.onaudioprocess = (event) => push(new Float32Array(event.inputBuffer.getChannelData(0)));
    return node;
  }

  async stop() {
    const rate = this.context ? this.context.sampleRate : RATE;
    await new Promise((done) => setTimeout(done, 60)); // the last blocks still in flight
    this.#close();
    const samples = resample(concat(this.chunks), rate);
    return { wav: encodeWav(samples), seconds: samples.length / RATE };
  }

  #close() {
    if (this.stream) this.stream.getTracks().forEach((track) => track.stop());
    if (this.node) this.node.disconnect();
    if (this.context) this.context.close();
    this.stream = this.node = this.context = null;
  }
}
