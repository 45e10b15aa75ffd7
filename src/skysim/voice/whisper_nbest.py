"""Whisper's n best transcripts, and the planner in the loop that picks among them.

faster-whisper's ``transcribe`` keeps only the best beam; CTranslate2's ``generate`` can
return the ``num_hypotheses`` best of the beam search. `hypotheses` decodes one short
command (< 30 s, one window) that way, with the same prompt and options as ``transcribe``.
`choose` keeps Whisper's best unless the offline planner refuses it, and then takes the
first alternative that (1) the planner understands, (2) is sure enough by its own scores,
(3) differs from the best by at most `MAX_EDIT` words and (4) drops no word that makes the
planner refuse (a negation, a question, a condition) and replaces no number by another: a
doubtful transcript may be repaired ("radius on two meters" -> "radius of two meters",
"form a five" -> "form a star"), never turned into another command.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from skysim.planners.offline import lexicon as lx
from skysim.voice.judge import KEEP_WORDS, edit_distance
from skysim.voice.whisper_score import Scored, score_texts
from skysim.voice.whisper_text import confidence, normalise

MAX_EDIT = 2
"""Most words an alternative may differ from Whisper's best by."""
NUMBERS = frozenset({*lx.SMALL_NUMBERS, *lx.TENS, *lx.SCALES, *lx.FRACTIONS,
                     *lx.MULTIPLIER_WORDS, "point", "minus", "oh", "once", "pair", "couple"})
"""Words an alternative may add (Whisper's "to meters" -> "two meters") but not replace:
"five by six" must not become "twelve by six"."""


@dataclass(frozen=True)
class Hypothesis:
    text: str
    """Normalised (planner's spoken words)."""
    confidence: float
    written: str = ""
    """As Whisper wrote it."""
    logprob: float = 0.0
    """Its tokens' summed log probability in the beam, nats."""


@dataclass(frozen=True)
class Decoded:
    """One window's n best, and Whisper's judge of other texts for the same audio."""

    found: list[Hypothesis]
    """Best first."""
    no_speech_prob: float
    judge: Callable[[Sequence[str]], list[Scored]] = field(repr=False)
    """Written texts -> their scores against this audio (call under the model's lock)."""


def hypotheses(model: Any, pcm: np.ndarray, language: str, prompt: str | None, n_best: int,
               options: dict[str, Any]) -> Decoded:
    """The ``n_best`` transcripts of ``pcm`` (16 kHz float32, < 30 s), best first, from a
    beam at least ``n_best`` wide (8 costs about what 5 does: the encoder dominates)."""
    from faster_whisper.audio import pad_or_trim
    from faster_whisper.tokenizer import Tokenizer
    from faster_whisper.transcribe import get_compression_ratio, get_suppressed_tokens

    tokenizer = Tokenizer(model.hf_tokenizer, model.model.is_multilingual,
                          task="transcribe", language=language)
    previous = tokenizer.encode(" " + prompt.strip()) if prompt else []
    start = model.get_prompt(tokenizer, previous, without_timestamps=True)
    features = pad_or_trim(model.feature_extractor(pcm)[..., :-1])
    encoded = model.encode(features)
    result = model.model.generate(
        encoded, [start], beam_size=max(options["beam_size"], n_best),
        num_hypotheses=n_best, return_scores=True, return_no_speech_prob=True,
        max_length=model.max_length, suppress_blank=True,
        suppress_tokens=get_suppressed_tokens(tokenizer, [-1]))[0]
    found = []
    for tokens, score in zip(result.sequences_ids, result.scores, strict=True):
        avg_logprob = score * len(tokens) / (len(tokens) + 1)
        text = tokenizer.decode(tokens).strip()
        sure = confidence([(avg_logprob, result.no_speech_prob, get_compression_ratio(text))])
        found.append(Hypothesis(normalise(text), sure, text, score * len(tokens)))
    frames = min(len(pcm) // model.feature_extractor.hop_length, features.shape[-1])
    return Decoded(found, result.no_speech_prob, lambda texts: score_texts(
        model, tokenizer, start, encoded, frames, texts))


def keeps_refusal_words(best: str, other: str) -> bool:
    """No negation, condition or question word lost, and no number replaced by another: a
    number may be lost only where the alternative brings in none ("form a *five*", which
    the planner refused, -> "form a star"; never "five by six" -> "twelve by six")."""
    lost, added = set(best.split()) - set(other.split()), set(other.split()) - set(best.split())
    if lost & KEEP_WORDS or (lost & NUMBERS and added & NUMBERS):
        return False
    return not best.endswith("?") or other.endswith("?")


def choose(found: Sequence[Hypothesis], understands: Callable[[str], bool],
           min_confidence: float) -> Hypothesis:
    """Whisper's best, or the first close alternative the planner understands (see above)."""
    best = found[0]
    if understands(best.text):
        return best
    for other in found[1:]:
        if (other.confidence >= min_confidence
                and edit_distance(best.text.split(), other.text.split()) <= MAX_EDIT
                and keeps_refusal_words(best.text, other.text) and understands(other.text)):
            return other
    return best


REPAIR_FROM = 3
"""Hypotheses (best first) whose repairs are tried."""
MAX_JUDGED = 8
"""Repairs the planner understands that Whisper judges (~0.2 s of CPU each, base); the
nearest by sound of the best hypotheses first."""


def repaired(decoded: Decoded, repairs: Callable[[str], Sequence[str]],
             understands: Callable[[str], bool], min_confidence: float) -> Hypothesis | None:
    """The repair of one of the `REPAIR_FROM` best hypotheses (``repairs``: written text ->
    written candidates, nearest first, `skysim.voice.repair`) that the planner understands
    and Whisper finds most likely for the audio, if Whisper is sure enough of it; else
    None."""
    texts = dict.fromkeys(t for h in decoded.found[:REPAIR_FROM] for t in repairs(h.written))
    planned = [t for t in texts if understands(normalise(t))][:MAX_JUDGED]
    scored = [s for s in decoded.judge(planned)
              if s.confidence(decoded.no_speech_prob) >= min_confidence]
    if not scored:
        return None
    best = max(scored, key=lambda s: s.logprob)
    return Hypothesis(normalise(best.text), best.confidence(decoded.no_speech_prob), best.text)


def contradiction(found: Sequence[Hypothesis], chosen: str,
                  plans: Callable[[str], Any], same: Callable[[Any, Any], bool]) -> float:
    """The share of the beam's probability (softmax of the hypotheses' log probabilities)
    on hypotheses the planner would fly *otherwise* than ``chosen``; 0..1.

    plans: text -> its plan, or None when the planner refuses it; same: whether two plans
    fly the same. "Form a sphere" with "form a square" close behind is ambiguous, however
    sure Whisper is of its first choice."""
    mine = plans(chosen)
    if mine is None or not found:
        return 0.0
    logp = np.array([h.logprob for h in found], dtype=np.float64)
    if not np.all(np.isfinite(logp)):
        return 1.0
    weight = np.exp(logp - logp.max())
    weight /= weight.sum()
    other = [(p := plans(h.text)) is not None and not same(p, mine) for h in found]
    return float(weight[np.array(other)].sum())
