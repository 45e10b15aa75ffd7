// AudioWorklet processor for push-to-talk (voice.js): posts each block of the first input
// channel (Float32Array, the context's sample rate) to the page; outputs silence.

class PcmCapture extends AudioWorkletProcessor {
  process(inputs) {
    const channel = inputs[0] && inputs[0][0];
    if (channel && channel.length) this.port.postMessage(channel.slice(0));
    return true;
  }
}

registerProcessor("skysim-pcm", PcmCapture);
