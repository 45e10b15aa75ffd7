"""The recogniser's vocabulary, read from the offline planner's own word tables at run time.

Every upper-case table (dict keys, set/tuple members) of every module of
``skysim.planners.offline`` is split into words, so a synonym added to the planner is heard
the next time a decoder is built. Pronunciations come from the pocketsphinx wheel's
dictionary, else from `skysim.voice.pronounce.PHONES`.
"""

from __future__ import annotations

import functools
import importlib
import pkgutil
import re
from pathlib import Path

from skysim.voice.pronounce import PHONES, WRITTEN_ONLY

_WORD = re.compile(r"[a-z]+(?:'[a-z]+)?|'")


@functools.cache
def planner_words() -> frozenset[str]:
    """Every word of the offline planner's tables (lower case, letters and apostrophes)."""
    import skysim.planners.offline as offline

    words: set[str] = set()
    for info in pkgutil.iter_modules(offline.__path__):
        module = importlib.import_module(f"{offline.__name__}.{info.name}")
        for name, table in vars(module).items():
            if not name.lstrip("_").isupper() or name.startswith("__"):
                continue
            items = table.keys() if isinstance(table, dict) else table
            if not isinstance(items, set | frozenset | tuple | list | type({}.keys())):
                continue
            for item in items:
                if isinstance(item, str):
                    words.update(w for w in item.lower().split() if _WORD.fullmatch(w))
    return frozenset(words)


def spoken_words(extra: set[str] | frozenset[str] = frozenset()) -> frozenset[str]:
    """The planner's words as said (written-only forms replaced by their spoken cover),
    plus ``extra`` (the training sentences' words)."""
    words = set(extra)
    for word in planner_words():
        cover = WRITTEN_ONLY.get(word, word)
        words.update(cover.split())
    return frozenset(words)


@functools.cache
def base_dictionary(path: str) -> dict[str, list[str]]:
    """The wheel's dictionary: word -> its pronunciations (phone strings)."""
    entries: dict[str, list[str]] = {}
    for line in Path(path).read_text(encoding="utf-8").splitlines():
        head, _, phones = line.partition(" ")
        entries.setdefault(head.split("(")[0], []).append(phones.strip())
    return entries


def dictionary_text(words: frozenset[str], base: dict[str, list[str]]) -> tuple[str, list[str]]:
    """A pocketsphinx dictionary for ``words``; returns (text, words with no pronunciation)."""
    lines, missing = [], []
    for word in sorted(words):
        phones = base.get(word) or ([PHONES[word]] if word in PHONES else [])
        if not phones:
            missing.append(word)
        for i, p in enumerate(phones):
            lines.append(f"{word}{'' if i == 0 else f'({i + 1})'} {p}")
    return "\n".join(lines) + "\n", missing
