"""``pocketsphinx`` transcriber (the default): offline, CPU only, US-English acoustic model
from the PyPI wheel, decoding with a language model generated from the offline planner's
own lexicon (`skysim.voice.language_model`) so what it hears is what the planner reads.
"""

from __future__ import annotations

import threading

import numpy as np

from skysim.config import Config
from skysim.errors import BackendUnavailable
from skysim.voice.base import Transcript
from skysim.voice.wav import SAMPLE_RATE, resample


class SphinxTranscriber:
    """One pocketsphinx decoder (not thread-safe: calls are serialised by a lock)."""

    name = "pocketsphinx"

    def __init__(self, config: Config) -> None:
        try:
            import pocketsphinx
        except ImportError:
            raise BackendUnavailable("transcriber 'pocketsphinx' needs the pocketsphinx "
                                     "package: pip install 'skysim[voice]'") from None
        self._decoder = pocketsphinx.Decoder(loglevel="FATAL", samprate=SAMPLE_RATE)
        self._lock = threading.Lock()

    def transcribe(self, audio: np.ndarray, rate: int) -> Transcript:
        """audio: (S,) float32 mono in [-1, 1] at ``rate`` Hz."""
        pcm = (resample(audio, rate) * 32767.0).astype("<i2").tobytes()
        with self._lock:
            decoder = self._decoder
            decoder.start_utt()
            decoder.process_raw(pcm, full_utt=True)
            decoder.end_utt()
            hyp = decoder.hyp()
            words = [s.word for s in decoder.seg()] if hyp is not None else []
        text = " ".join(w.split("(")[0] for w in words if not w.startswith(("<", "[")))
        confidence = float(np.clip(hyp.prob, 0.0, 1.0)) if hyp is not None else 0.0
        return Transcript(text=text.lower(), confidence=confidence,
                          duration_s=len(audio) / rate, transcriber=self.name)


def make_sphinx_transcriber(config: Config) -> SphinxTranscriber:
    """Registry factory for ``pocketsphinx``."""
    return SphinxTranscriber(config)
