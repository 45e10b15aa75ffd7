"""Repairing a Whisper transcript into the planner's words, by sound.

Whisper writes English, not SkySim: "Remain into a 5x6 grid", "blend" for "land", "form a
hex under the radius 3 meters". `Repairer.candidates` proposes transcripts in which one or
two short spans (1 to `MAX_SPAN` words, at least one of them a word the planner
does not know or could not place) are replaced by phrases of the planner's own
training sentences that sound alike: the phone edit distance between their CMU
pronunciations (pocketsphinx's dictionary) is at most `MAX_PHONE_DISTANCE` of the longer
(for a word the dictionary lacks, "orward", spellings are compared instead).

What a repair may never touch is fixed by words, not by sound: a span holding a number, a
negation, a condition, a question or modal word, a halt verb or a "?" is left as it is,
and no replacement brings one in. A repair can turn "blend" into "land", never "do not
land" into "land", "five by six" into "twelve by six" or "can you land" into a command;
and a direction it is given ("left", "clockwise") stays.
Whisper then judges the candidates against the audio (`skysim.voice.whisper_score`) and the
planner-in-the-loop (`skysim.voice.whisper_nbest.choose`) takes the best it understands.
"""

from __future__ import annotations

import functools
import itertools
import re
from collections.abc import Iterable, Sequence

from skysim.planners.offline import lexicon as lx
from skysim.planners.offline.intent import HALT_VERBS
from skysim.voice.judge import KEEP_WORDS
from skysim.voice.whisper_nbest import NUMBERS

MAX_SPAN = 3
"""Most words one replaced span holds (and most words a replacement phrase holds)."""
MAX_PHONE_DISTANCE = 0.45
"""Most phone edits between a span and its replacement, as a fraction of the longer."""
MAX_LETTER_DISTANCE = 0.3
"""... and letter edits, for a span with a word the dictionary cannot pronounce."""
PER_SPAN = 4
"""Replacements kept per span (the nearest by sound)."""
MAX_CANDIDATES = 48
"""Candidates returned per transcript (single repairs first, then pairs), nearest first."""
DIRECTION_WORDS = frozenset(w for phrase in (*lx.DIRECTIONS, *lx.CLOCKWISE,
                                             *lx.COUNTER_CLOCKWISE, *lx.COMPASS_WORDS)
                            for w in phrase.split())
PROTECTED = frozenset(KEEP_WORDS | NUMBERS | HALT_VERBS
                      | {"stay", "hold", "hover", "freeze", "wait", "pause"})
"""Words a repair neither replaces nor brings in: each can turn a refusal into a flight,
one number into another, or a stop into a move (the planner in the loop's `KEEP_WORDS` and
`NUMBERS`, halt verbs, and words that hold the swarm)."""
_WORD = re.compile(r"[a-z]+")


def _editable(word: str) -> str | None:
    """A written word -> its lower-case letters when a repair may replace it, else None."""
    bare = word.strip(".,!;:\"").lower()
    if not _WORD.fullmatch(bare) or bare in PROTECTED or bare in DIRECTION_WORDS:
        return None
    return bare


class Repairer:
    """Replacement phrases from ``sentences`` (spoken, lower case), pronounced by
    ``dictionary`` (word -> phone strings, first used)."""

    def __init__(self, sentences: Iterable[str], dictionary: dict[str, list[str]]) -> None:
        self._phones = {w: p[0].split() for w, p in dictionary.items() if p}
        self._symbols: dict[str, str] = {}
        phrases: dict[str, str] = {}
        for sentence in sentences:
            words = sentence.split()
            for n in range(1, MAX_SPAN + 1):
                for i in range(len(words) - n + 1):
                    gram = words[i:i + n]
                    if any(w in PROTECTED for w in gram):
                        continue
                    code = self._code(gram)
                    if code:
                        phrases.setdefault(code, " ".join(gram))
        self._known = frozenset(w for s in phrases.values() for w in s.split())
        self._codes = list(phrases)
        self._phrases = [phrases[c] for c in self._codes]

    def _code(self, words: Sequence[str]) -> str | None:
        """Words -> one character per phone; None when a word has no pronunciation."""
        out = []
        for word in words:
            phones = self._phones.get(word)
            if phones is None:
                return None
            out += [self._symbols.setdefault(p, chr(0x100 + len(self._symbols)))
                    for p in phones]
        return "".join(out)

    def near(self, words: Sequence[str]) -> list[tuple[str, float]]:
        """Planner phrases that sound like ``words`` (lower case), nearest first."""
        from rapidfuzz import process
        from rapidfuzz.distance import Levenshtein

        code, spoken = self._code(words), " ".join(words)
        if code:
            found = process.extract(code, self._codes, scorer=Levenshtein.normalized_distance,
                                    score_cutoff=MAX_PHONE_DISTANCE, limit=PER_SPAN + 1)
        else:  # a word with no pronunciation ("orward"): compare spellings instead
            found = process.extract(spoken, self._phrases, scorer=Levenshtein.normalized_distance,
                                    score_cutoff=MAX_LETTER_DISTANCE, limit=PER_SPAN + 1)
        return [(self._phrases[i], d) for _, d, i in found if self._phrases[i] != spoken][
            :PER_SPAN]

    def candidates(self, text: str, suspects: frozenset[str] = frozenset()) -> list[str]:
        """Transcripts with one or two spans of ``text`` replaced by sound-alike planner
        phrases (see the module doc), in its written form, nearest by summed phone distance
        first; never ``text`` itself. A span holds a
        word the planner does not know or one of ``suspects`` (words the planner knows but
        could not place here: "swap with the *long* directly opposite")."""
        written = text.split()
        bare = [_editable(w) for w in written]
        spans = []
        for i in range(len(written)):
            for j in range(i + 1, min(i + MAX_SPAN, len(written)) + 1):
                if any(b is None for b in bare[i:j]):
                    break
                if all(b in self._known and b not in suspects for b in bare[i:j]):
                    continue  # only spans with a word the planner cannot use
                spans += [(i, j, p, d) for p, d in self.near(bare[i:j])]  # type: ignore[arg-type]
        singles = [((s,), s[3]) for s in spans]
        pairs = [((a, b), a[3] + b[3]) for a, b in itertools.combinations(spans, 2)
                 if a[1] <= b[0] or b[1] <= a[0]]
        out: dict[str, None] = {}
        for group, _ in sorted(singles, key=lambda g: g[1]) + sorted(pairs, key=lambda g: g[1]):
            repaired = _apply(written, group)
            if repaired != text:
                out.setdefault(repaired)
            if len(out) >= MAX_CANDIDATES:
                break
        return list(out)


def _apply(written: list[str], group: Sequence[tuple[int, int, str, float]]) -> str:
    """``written`` with each (start, end, phrase) span replaced; a replaced first word keeps
    its capital, a replaced last word its closing punctuation."""
    words = list(written)
    for start, end, phrase, _ in sorted(group, reverse=True):
        new = phrase.split()
        if start == 0 and written[0][:1].isupper():
            new[0] = new[0].capitalize()
        tail = written[end - 1][len(written[end - 1].rstrip(".,!;:\"")):]
        new[-1] += tail
        words[start:end] = new
    return " ".join(words)


@functools.cache
def planner_repairer() -> Repairer:
    """The repairer over the recogniser's training sentences and pocketsphinx's dictionary
    (with `skysim.voice.pronounce.PHONES` for the planner words it lacks)."""
    from pathlib import Path

    import pocketsphinx

    from skysim.voice.corpus import training_sentences
    from skysim.voice.pronounce import PHONES
    from skysim.voice.vocabulary import base_dictionary

    path = Path(pocketsphinx.get_model_path()) / "en-us" / "cmudict-en-us.dict"
    dictionary = dict(base_dictionary(str(path)))
    for word, phones in PHONES.items():
        dictionary.setdefault(word, [phones])
    return Repairer(training_sentences(), dictionary)
