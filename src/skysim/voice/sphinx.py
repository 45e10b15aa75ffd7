"""``pocketsphinx`` transcriber (the default): offline, CPU only, the US-English acoustic model
of the PyPI wheel, decoding with a trigram model built at start-up from the offline
planner's own word tables and commands (`skysim.voice.corpus`, `.language_model`), so
what it hears is what the planner reads and free speech does not wander.
"""

from __future__ import annotations

import math
import tempfile
import threading
from pathlib import Path

import numpy as np

from skysim.config import Config
from skysim.errors import BackendUnavailable
from skysim.voice.base import Transcript
from skysim.voice.corpus import training_sentences
from skysim.voice.language_model import build_arpa
from skysim.voice.vocabulary import base_dictionary, dictionary_text, spoken_words
from skysim.voice.wav import SAMPLE_RATE, resample

LANGUAGE_WEIGHT = 6.5
"""pocketsphinx ``lw``: how much the language model counts against the acoustics."""


def model_files(directory: Path, dictionary: str) -> tuple[Path, Path, list[str]]:
    """Write the generated ARPA model and dictionary into ``directory``.

    dictionary: path of the wheel's CMU dictionary. Returns (lm path, dict path, words with
    no pronunciation: these are left out of both).
    """
    sentences = training_sentences()
    words = spoken_words({w for s in sentences for w in s.split()})
    text, missing = dictionary_text(words, base_dictionary(dictionary))
    heard = words - set(missing)
    sentences = tuple(s for s in sentences if set(s.split()) <= heard)
    lm, dic = directory / "skysim.arpa", directory / "skysim.dict"
    lm.write_text(build_arpa(sentences, heard), encoding="utf-8")
    dic.write_text(text, encoding="utf-8")
    return lm, dic, missing


class SphinxTranscriber:
    """One pocketsphinx decoder (not thread-safe: calls are serialised by a lock)."""

    name = "pocketsphinx"

    def __init__(self, config: Config) -> None:
        try:
            import pocketsphinx
        except ImportError:
            raise BackendUnavailable("transcriber 'pocketsphinx' needs the pocketsphinx "
                                     "package: pip install 'skysim[voice]'") from None
        models = Path(pocketsphinx.get_model_path()) / "en-us"
        with tempfile.TemporaryDirectory(prefix="skysim-voice-") as tmp:
            lm, dic, self.missing = model_files(Path(tmp), str(models / "cmudict-en-us.dict"))
            self._decoder = pocketsphinx.Decoder(
                hmm=str(models / "en-us"), lm=str(lm), dict=str(dic), samprate=SAMPLE_RATE,
                lw=LANGUAGE_WEIGHT, loglevel="FATAL")
        self._lock = threading.Lock()

    def transcribe(self, audio: np.ndarray, rate: int) -> Transcript:
        """audio: (S,) float32 mono in [-1, 1] at ``rate`` Hz -> words and confidence."""
        pcm = (resample(audio, rate) * 32767.0).astype("<i2").tobytes()
        with self._lock:
            decoder = self._decoder
            decoder.start_utt()
            decoder.process_raw(pcm, full_utt=True)
            decoder.end_utt()
            hyp = decoder.hyp()
            segments = [(s.word, s.prob) for s in decoder.seg()] if hyp is not None else []
        words = [(w.split("(")[0], p) for w, p in segments if not w.startswith(("<", "["))]
        return Transcript(text=" ".join(w for w, _ in words).lower(),
                          confidence=confidence([p for _, p in words]),
                          duration_s=len(audio) / rate, transcriber=self.name)


def confidence(posteriors: list[float]) -> float:
    """Geometric mean of the words' lattice posteriors (each 0..1), 0 for no words: one
    doubtful word in a short command lowers it more than in a long one."""
    if not posteriors:
        return 0.0
    logs = [math.log(min(max(p, 1e-6), 1.0)) for p in posteriors]
    return float(math.exp(sum(logs) / len(logs)))


def make_sphinx_transcriber(config: Config) -> SphinxTranscriber:
    """Registry factory for ``pocketsphinx``."""
    return SphinxTranscriber(config)
