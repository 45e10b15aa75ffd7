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

PAD_S = 0.3
"""Background added before and after the audio, s: speech that starts at the first sample
loses its first words ("do not land" was heard as "land" with confidence 1.0)."""
FRAME = 320
"""20 ms at 16 kHz, samples."""
NOISE_FLOOR_DB = 25.0
"""White noise is added this far below the speech power, dB (None: none). The acoustic
model was trained on recorded speech, which always has a noise floor; digitally clean
audio (synthesised, gated, denoised) with spectral holes and exact-zero silences decodes
far worse (measured: 35 % WER clean, 5 % at 20 dB SNR, en-gb voice), while audio that is
already noisy is barely changed."""
DECODER_OPTIONS: dict[str, object] = {"lw": 6.5, "dither": True}
"""pocketsphinx settings: ``lw`` how much the language model counts against the acoustics;
``dither`` adds 1-bit noise so digital silence (synthesised or gated audio) does not
upset the feature normalisation."""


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
                loglevel="FATAL", **DECODER_OPTIONS)
        self._lock = threading.Lock()

    def transcribe(self, audio: np.ndarray, rate: int) -> Transcript:
        """audio: (S,) float32 mono in [-1, 1] at ``rate`` Hz -> words and confidence."""
        pcm = (np.clip(padded(condition(resample(audio, rate))), -1.0, 1.0) * 32767.0)
        pcm = pcm.astype("<i2")
        pcm = pcm.tobytes()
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


def condition(audio: np.ndarray, floor_db: float | None = None) -> np.ndarray:
    """audio: (S,) float32 at 16 kHz, with seeded white noise added so its noise floor is at
    least ``floor_db`` below its speech power (the same input gives the same output).

    Speech power: the mean of the loudest 20 ms frames' power (top 30 %); the existing floor:
    the quietest 10 % of frames. Audio already that noisy is returned unchanged.
    """
    floor_db = NOISE_FLOOR_DB if floor_db is None else floor_db
    power = _frame_powers(audio)
    if floor_db is None or len(power) < 10:
        return audio
    speech = float(np.mean(power[int(0.7 * len(power)):]))
    missing = speech / 10 ** (floor_db / 10) - _floor(power)
    if missing <= 0:
        return audio
    noise = np.random.default_rng(0).normal(0.0, np.sqrt(missing), audio.shape)
    return (audio + noise).astype(np.float32)


def padded(audio: np.ndarray, seconds: float = PAD_S) -> np.ndarray:
    """audio: (S,) float32 at 16 kHz with ``seconds`` of seeded noise at its own floor's
    power (its quietest 10 % of 20 ms frames) before and after it."""
    n = int(seconds * SAMPLE_RATE)
    power = _frame_powers(audio)
    sigma = np.sqrt(_floor(power)) if len(power) else 0.0
    pad = np.random.default_rng(1).normal(0.0, sigma, (2, n)).astype(np.float32)
    return np.concatenate([pad[0], audio, pad[1]])


def _frame_powers(audio: np.ndarray) -> np.ndarray:
    """Mean power of each whole 20 ms frame, sorted ascending."""
    frames = audio[: audio.size // FRAME * FRAME].reshape(-1, FRAME).astype(np.float64)
    return np.sort(np.mean(frames ** 2, axis=1))


def _floor(power: np.ndarray) -> float:
    return float(np.mean(power[: max(1, len(power) // 10)]))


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
