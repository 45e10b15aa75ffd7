"""A second Whisper's opinion on a spoken command, weighed by the plans the two would fly.

Whisper base and tiny.en were trained apart and mishear apart: where base writes "or must
air up radius 2 meters", tiny.en may hear "form a sphere at radius 2 meters"; where base is
sure of "form a circle", tiny.en may be as sure of "form a star". `agree` weighs the two at
the level that matters, the plan: when the first model is unsure or refused, the second
may be flown instead, and when both would fly, but differently, neither is flown.

The second may never win by losing what made the first a refusal: a negation, condition,
question or modal word of the first's, or a number replaced by another
(`skysim.voice.whisper_nbest.keeps_refusal_words`): "do not land" heard as "land" by the
second stays refused.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

from skysim.voice.whisper_nbest import keeps_refusal_words

SURE_ENOUGH = 0.9
"""A first opinion the planner flies at this confidence or above is not checked. Chosen on
the tuned and looked-at voices, where the first model's wrong flights were at 0.52 and 0.62
and checking from 0.7 up to always gave the same flights; 0.9 asks on about a third of
utterances."""


@dataclass(frozen=True)
class Opinion:
    """One model's transcript (planner's spoken words), its confidence (0..1) and the plan
    the offline planner would fly for it (None: refused)."""

    text: str
    confidence: float
    plan: Any = None
    otherwise: str = ""
    """The other opinion's text, when it would fly another plan and so capped this one."""

    def flyable(self, min_confidence: float) -> bool:
        return self.plan is not None and self.confidence >= min_confidence


def needs_second(first: Opinion) -> bool:
    """Whether to ask a second model: the first is refused or less than `SURE_ENOUGH` sure."""
    return first.plan is None or first.confidence < SURE_ENOUGH


def agree(first: Opinion, second: Opinion, min_confidence: float,
          same: Callable[[Any, Any], bool]) -> Opinion:
    """The opinion to act on.

    - Both flyable (planned, at least ``min_confidence``), with plans that are not `same`:
      the first, its confidence capped at 1 - the second's (so refused by any second
      opinion surer than 1 - ``min_confidence``) and the second's text kept as
      ``otherwise``; a grid "at three meters" against one "at two meters" included.
    - Else the first when it is flyable; else the second when it is flyable and keeps the
      first's refusal words; else the first.
    """
    if first.flyable(min_confidence):
        if second.flyable(min_confidence) and not same(first.plan, second.plan):
            return replace(first, confidence=min(first.confidence, 1.0 - second.confidence),
                           otherwise=second.text)
        return first
    if second.flyable(min_confidence) and keeps_refusal_words(first.text, second.text):
        return second
    return first
