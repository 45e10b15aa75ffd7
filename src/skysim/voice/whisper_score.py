"""Whisper as a judge: how likely Whisper finds a given text for the audio it heard.

`score_texts` runs Whisper's decoder forced along each candidate text (CTranslate2's
``align``, which returns the probability of every text token given the audio, the prompt
and the tokens before it), batched over candidates that share one encoded window. A
candidate is scored in Whisper's written form ("Form a 5x6 grid at 2 meters height."):
spelled-out numbers or missing capitals are improbable to it even when they sound right.
The closing punctuation stands in for the end of the utterance, which ``align`` does not
score: a candidate that stops before the speech does pays for its early ".".
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from skysim.voice.whisper_text import LOGPROB_LOST, LOGPROB_SURE

MIN_TOKEN_PROBABILITY = 1e-4
"""A candidate with a token Whisper finds less likely than this is not what was said."""


@dataclass(frozen=True)
class Scored:
    text: str
    """As scored (written form)."""
    logprob: float
    """Sum of its tokens' log probabilities, nats."""
    tokens: int
    least: float
    """Its least likely token's probability."""

    @property
    def mean_logprob(self) -> float:
        return self.logprob / max(self.tokens, 1)

    def confidence(self, no_speech_prob: float) -> float:
        """0..1 on the same scale as `skysim.voice.whisper_text.confidence`; 0 when one
        token is below `MIN_TOKEN_PROBABILITY`."""
        if self.least < MIN_TOKEN_PROBABILITY or not math.isfinite(self.logprob):
            return 0.0
        sure = (self.mean_logprob - LOGPROB_LOST) / (LOGPROB_SURE - LOGPROB_LOST)
        return min(max(sure, 0.0), 1.0) * (1.0 - min(max(no_speech_prob, 0.0), 1.0))


def written(text: str) -> str:
    """``text`` with closing punctuation (a "." unless it ends in ".", "!" or "?")."""
    text = text.strip()
    return text if text.endswith((".", "!", "?")) else text + "."


def score_texts(model: Any, tokenizer: Any, start: Sequence[int], encoded: Any,
                frames: int, texts: Sequence[str]) -> list[Scored]:
    """Each of ``texts`` scored against one encoded window.

    model: faster-whisper's ``WhisperModel``; tokenizer: its ``Tokenizer``; start: the
    decoder's start tokens (prompt included), as for decoding; encoded: ``model.encode``'s
    (1, 1500, d) output; frames: mel frames of real audio in the window (<= 3000).
    """
    import ctranslate2

    if not texts:
        return []
    tokens = [tokenizer.encode(" " + written(t)) for t in texts]
    batch = ctranslate2.StorageView.from_array(
        np.repeat(np.asarray(encoded), len(texts), axis=0))
    results = model.model.align(batch, list(start), tokens, [frames] * len(texts))
    scored = []
    for text, toks, result in zip(texts, tokens, results, strict=True):
        p = np.asarray(result.text_token_probs, dtype=np.float64)
        p = p if p.size else np.zeros(1)
        logp = np.log(np.maximum(p, 1e-30))
        scored.append(Scored(written(text), float(logp.sum()), len(toks), float(p.min())))
    return scored
