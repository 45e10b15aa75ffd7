"""Whisper's n best transcripts, and the planner in the loop that picks among them.

faster-whisper's ``transcribe`` keeps only the best beam; CTranslate2's ``generate`` can
return the ``num_hypotheses`` best of the beam search. `hypotheses` decodes one short
command (< 30 s, one window) that way, with the same prompt and options as ``transcribe``.
`choose` keeps Whisper's best unless the offline planner refuses it, and then takes the
first alternative that (1) the planner understands, (2) is sure enough by its own scores,
(3) differs from the best by at most `MAX_EDIT` words and (4) drops no number and no word
that makes the planner refuse (a negation, a question, a condition): a doubtful transcript
may be repaired ("radius on two meters" -> "radius of two meters"), never turned into
another command.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from skysim.voice.judge import edit_distance
from skysim.voice.whisper_text import confidence, normalise

MAX_EDIT = 2
"""Most words an alternative may differ from Whisper's best by."""
KEEP_WORDS = frozenset({"not", "no", "never", "dont", "don't", "do", "if", "when", "unless",
                        "until", "can", "could", "would", "should", "why", "what", "how"})
"""Words whose loss could turn a refused sentence into a flown one."""
_NUMBER_WORDS = ("zero one two three four five six seven eight nine ten eleven twelve "
                 "thirteen fourteen fifteen sixteen seventeen eighteen nineteen twenty "
                 "thirty forty fifty sixty seventy eighty ninety hundred thousand point half")
NUMBERS = frozenset(_NUMBER_WORDS.split())
"""Words an alternative may add (Whisper's "to meters" -> "two meters") but not lose or
replace: "five by six" must not become "twelve by six"."""


@dataclass(frozen=True)
class Hypothesis:
    text: str
    """Normalised (planner's spoken words)."""
    confidence: float


def hypotheses(model: Any, pcm: np.ndarray, language: str, prompt: str | None, n_best: int,
               options: dict[str, Any]) -> list[Hypothesis]:
    """The ``n_best`` transcripts of ``pcm`` (16 kHz float32, < 30 s), best first."""
    from faster_whisper.audio import pad_or_trim
    from faster_whisper.tokenizer import Tokenizer
    from faster_whisper.transcribe import get_compression_ratio, get_suppressed_tokens

    tokenizer = Tokenizer(model.hf_tokenizer, model.model.is_multilingual,
                          task="transcribe", language=language)
    previous = tokenizer.encode(" " + prompt.strip()) if prompt else []
    start = model.get_prompt(tokenizer, previous, without_timestamps=True)
    features = pad_or_trim(model.feature_extractor(pcm)[..., :-1])
    result = model.model.generate(
        model.encode(features), [start], beam_size=options["beam_size"],
        num_hypotheses=n_best, return_scores=True, return_no_speech_prob=True,
        max_length=model.max_length, suppress_blank=True,
        suppress_tokens=get_suppressed_tokens(tokenizer, [-1]))[0]
    found = []
    for tokens, score in zip(result.sequences_ids, result.scores, strict=True):
        avg_logprob = score * len(tokens) / (len(tokens) + 1)
        text = tokenizer.decode(tokens).strip()
        sure = confidence([(avg_logprob, result.no_speech_prob, get_compression_ratio(text))])
        found.append(Hypothesis(normalise(text), sure))
    return found


def _keeps_refusal_words(best: str, other: str) -> bool:
    lost = set(best.split()) - set(other.split())
    return not (lost & (KEEP_WORDS | NUMBERS)) and (not best.endswith("?") or other.endswith("?"))


def choose(found: Sequence[Hypothesis], understands: Callable[[str], bool],
           min_confidence: float) -> Hypothesis:
    """Whisper's best, or the first close alternative the planner understands (see above)."""
    best = found[0]
    if understands(best.text):
        return best
    for other in found[1:]:
        if (other.confidence >= min_confidence
                and edit_distance(best.text.split(), other.text.split()) <= MAX_EDIT
                and _keeps_refusal_words(best.text, other.text) and understands(other.text)):
            return other
    return best
