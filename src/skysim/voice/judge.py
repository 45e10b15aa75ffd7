"""Scoring speech against text: word error rate, the planner's nearest known command ("did
you mean ...?"), and whether a transcript's plan is the typed command's plan, geometrically.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence

import numpy as np

from skysim.errors import SkySimError
from skysim.planners.offline.intent import CONDITIONS, MODALS, NEGATIONS, QUESTION_WORDS

KEEP_WORDS = frozenset(NEGATIONS | CONDITIONS | QUESTION_WORDS | MODALS
                       | {"do", "does", "did", "don't", "dont", "should"})
"""Words whose loss could turn a refused sentence into a flown one (the planner's own
negation, condition, question and modal words)."""
GOAL_TOL_M = 0.05
"""A transcript flies "the same" as the typed command when every goal is this close, m."""


def edit_distance(a: Sequence[str], b: Sequence[str]) -> int:
    """Levenshtein distance between two token sequences (substitution, insertion, deletion)."""
    row = list(range(len(b) + 1))
    for i, x in enumerate(a, 1):
        prev, row[0] = row[0], i
        for j, y in enumerate(b, 1):
            prev, row[j] = row[j], min(row[j] + 1, row[j - 1] + 1, prev + (x != y))
    return row[-1]


def word_error_rate(reference: str, hypothesis: str) -> float:
    """Word edits / reference words (0 = perfect; may exceed 1)."""
    ref = reference.lower().split()
    hyp = hypothesis.lower().replace("?", " ").split()  # whisper keeps a question's "?"
    return edit_distance(ref, hyp) / max(len(ref), 1)


@functools.cache
def known_commands() -> tuple[str, ...]:
    """Spoken commands the offline planner understands: the paper's, and the language
    benchmark's that it must fly (numbers spelled out)."""
    import tomllib

    from skysim.bench.language_cases import DEFAULT_CASES
    from skysim.voice.corpus import PAPER_COMMANDS
    from skysim.voice.spoken import spell_out

    cases = tomllib.loads(DEFAULT_CASES.read_text(encoding="utf-8")).get("case", [])
    typed = [*PAPER_COMMANDS, *(c["command"] for c in cases if c.get("expect") == "fly")]
    spoken = (spell_out(t) for t in typed)
    return tuple(dict.fromkeys(s for s in spoken if s))


_GLUE = frozenset({"a", "an", "the", "of", "at", "with", "to", "on", "in", "and", "please",
                   "all", "drones", "now", "is", "by"})


def _content(text: str) -> list[str]:
    return [w for w in text.lower().split() if w not in _GLUE] or text.lower().split()


def nearest_command(transcript: str, commands: Sequence[str] | None = None) -> str | None:
    """The known command with the fewest edits of content words (glue words such as "a",
    "of", "at" ignored) from ``transcript``; ties: the one with fewer edits of all words.
    None when every candidate would drop one of the transcript's `KEEP_WORDS`: "do not
    land" is not offered "land"."""
    words, content = transcript.lower().split(), _content(transcript)
    kept = set(transcript.lower().replace("?", " ").split()) & KEEP_WORDS
    pool = [c for c in (commands if commands is not None else known_commands())
            if kept <= set(c.lower().split())]
    if not pool:
        return None
    return min(pool, key=lambda c: (edit_distance(content, _content(c)),
                                    edit_distance(words, c.split()), len(c)))


def same_goals(a: np.ndarray, b: np.ndarray, tol: float = GOAL_TOL_M) -> bool:
    """a, b: (N, 3) m, world. True when one-to-one matched goals are all within ``tol``."""
    from skysim.bench.language_checks import match_deviation

    if a.shape != b.shape:
        return False
    worst, _ = match_deviation(a, b, False, tol)
    return worst <= tol


def plan_goals(command: str, drones: int, config: object) -> np.ndarray | None:
    """The offline planner's guarded goals of the last step, (N, 3) m, world, from the spawn
    grid; None when it refuses."""
    from skysim.bench.language import outcome_of_plan

    try:
        plan, start = _plan(command, drones, config)
        return outcome_of_plan(plan, start, config.geofence).goals
    except SkySimError:
        return None


def unused_words(command: str, drones: int, config: object) -> frozenset[str]:
    """The words the offline planner could not place when it refuses ``command`` for that
    reason (lower case); empty when it plans it or refuses it for another."""
    from skysim.errors import CommandNotUnderstood

    try:
        _plan(command, drones, config)
    except CommandNotUnderstood as error:
        return frozenset(w.lower() for span in error.unused for w in span.split())
    except SkySimError:
        pass
    return frozenset()


def _plan(command: str, drones: int, config: object) -> tuple[object, np.ndarray]:
    """The offline planner's plan of ``command`` for ``drones`` at rest on the spawn grid,
    and that grid (N, 3) m; raises as the planner does."""
    from skysim.planners.base import PlanContext
    from skysim.spawn import spawn_grid
    from skysim.types import SwarmState

    start = spawn_grid(drones, config.sim, config.geofence, config.seed)
    ctx = PlanContext(geofence=config.geofence, r_min=config.apf.r_min, home=start)
    return _offline(config).plan(command, SwarmState.at_rest(start), ctx), start


@functools.cache
def _offline(config: object) -> object:
    from skysim.bench.planner import make_planner

    return make_planner("offline", config)
