"""Text -> tokens -> quantities: numbers (digits or words) with their units, in SI.

``scan("a circle two and a half metres across")`` gives tokens ``a circle # across`` and
one quantity 2.5 (length, m). Lengths are metres, angles degrees, turns turns and
percentages ratios (50 % -> 0.5); a bare number keeps its value and ``dim=None``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from skysim.errors import CommandNotUnderstood
from skysim.planners.offline import lexicon as lx

MAX_COMMAND_CHARS = 1000
"""Longer commands are refused outright (keeps every later step cheap)."""

_CHAR_MAP = str.maketrans({"×": " x ", "−": "-", "–": "-", "—": " ", "°": " deg ",
                           "’": "'", "‘": "'", "“": '"', "”": '"', "µ": "u", "+": " "})
# Each pattern is linear: no nested or overlapping repetition.
_GRID_X = re.compile(r"(\d)\s*[x*]\s*(?=\d)")
_THREE_D = re.compile(r"\b[23] ?-?d\b")
_WORD_HYPHEN = re.compile(r"(?<=[a-z0-9])-(?=[a-z0-9])")
_LENGTH_UNITS = "|".join(sorted((u for u in lx.UNITS if u.isalpha()), key=len, reverse=True))
# "2,5 m" is 2.5 m (a comma decimal needs a unit after it: "1,2" alone is a list)
_COMMA_DECIMAL = re.compile(rf"(?<![\d,.])(\d+),(\d{{1,2}})(?=\s*(?:{_LENGTH_UNITS})\b)")
_THOUSANDS = re.compile(r"(?<![\d,.])\d{1,3}(?:,\d{3})+(?![\d,])(?=\s+[a-z])")
""""10,000 drones": a thousands separator (a coordinate list has spaces or brackets)."""
_CONTRACTIONS = ((re.compile(r"\bwon'?t\b"), "will not"), (re.compile(r"\bcan'?t\b"), "can not"),
                 (re.compile(r"\bain'?t\b"), "is not"), (re.compile(r"n't\b"), " not"),
                 (re.compile(r"\blet's\b"), "let us"), (re.compile(r"'d\b"), " would"),
                 (re.compile(r"'ll\b"), " will"), (re.compile(r"'re\b"), " are"),
                 (re.compile(r"'m\b"), " am"), (re.compile(r"'ve\b"), " have"),
                 (re.compile(r"'s\b"), " is"))
_SIGNED_AXIS = re.compile(r"(?<![\w.])([+-])\s*([xyz])\b")
_AXIS_WORDS = {"+x": "forward", "-x": "back", "+y": "left", "-y": "right", "+z": "up",
               "-z": "down"}
_NOT_NUMBERS = {"nan", "inf", "infinity", "infinite", "infinitely"}
_TOKEN = re.compile(r"-?(?:\d+(?:\.\d+)?|\.\d+)(?:e\d{1,3}(?![a-z]))?|[a-z]+|[^\s\w]")
MAX_NUMBER = 1e6
"""Larger (or non-finite) numbers are refused: no formation is a thousand kilometres."""
NUMBER = "#"
"""Token text of every number, so word look-ups never match a number."""


@dataclass(frozen=True)
class Token:
    """One word, punctuation mark or number (``text == NUMBER`` and ``value`` set)."""

    text: str
    value: float | None = None


@dataclass(frozen=True)
class Quantity:
    """A number and its unit: ``value`` in SI, tokens ``start`` to ``end`` (exclusive)."""

    value: float
    dim: str | None
    start: int
    end: int
    unit: str | None = None

    @property
    def bare(self) -> bool:
        """True when no unit was written (bare numbers are metres for lengths)."""
        return self.dim is None

    def is_count(self) -> bool:
        """A bare whole non-negative number, usable as a count (points, rows, ...)."""
        return self.bare and self.value >= 0 and float(self.value).is_integer()


@dataclass(frozen=True)
class Scan:
    """The tokens and quantities of one command."""

    text: str
    tokens: tuple[Token, ...]
    quantities: tuple[Quantity, ...]
    used: set[int] = field(default_factory=set, compare=False)
    """Token indices the parse has accounted for (see ``coverage``)."""

    def use(self, *indices: int) -> None:
        """Mark tokens ``indices`` as understood and used."""
        self.used.update(i for i in indices if 0 <= i < len(self.tokens))

    def use_span(self, start: int, end: int) -> None:
        """Mark tokens ``start`` to ``end`` (exclusive) as used."""
        self.use(*range(start, end))

    def use_quantity(self, q: Quantity) -> None:
        """Mark a quantity's number and unit tokens as used."""
        self.use_span(q.start, q.end)

    def use_phrase(self, phrase: str) -> bool:
        """Mark every occurrence of ``phrase`` as used; True when there was one."""
        length = len(phrase.split())
        starts = self.find(phrase)
        for i in starts:
            self.use_span(i, i + length)
        return bool(starts)

    def word(self, i: int) -> str:
        """Token text at ``i``, or "" outside the command."""
        return self.tokens[i].text if 0 <= i < len(self.tokens) else ""

    def matches(self, i: int, phrase: str) -> bool:
        """True when the words of ``phrase`` start at token ``i``."""
        words = phrase.split()
        return all(self.word(i + k) == w for k, w in enumerate(words))

    def find(self, phrase: str) -> list[int]:
        """Token indices where ``phrase`` starts."""
        first = phrase.split()[0]
        return [i for i, t in enumerate(self.tokens) if t.text == first and self.matches(i, phrase)]

    def has(self, phrase: str) -> bool:
        """True when ``phrase`` occurs."""
        return bool(self.find(phrase))

    def words(self) -> set[str]:
        """All word tokens."""
        return {t.text for t in self.tokens}

    def quantity_at(self, i: int) -> Quantity | None:
        """The quantity whose first token is ``i``."""
        return next((q for q in self.quantities if q.start == i), None)

    def quantity_ending(self, end: int) -> Quantity | None:
        """The quantity whose tokens end just before ``end``."""
        return next((q for q in self.quantities if q.end == end), None)


def normalise(text: str) -> str:
    """Lower-case, ASCII-ish text with "5x6" as "5 by 6" and word hyphens as spaces."""
    if len(text) > MAX_COMMAND_CHARS:
        raise CommandNotUnderstood(
            f"command too long ({len(text)} characters; the limit is {MAX_COMMAND_CHARS})")
    out = _SIGNED_AXIS.sub(lambda m: f" {_AXIS_WORDS[m.group(1) + m.group(2)]} ", text.lower())
    out = out.replace("@", " at ").replace("l/r", " left and right ")
    out = out.translate(_CHAR_MAP).replace("per cent", "percent")
    for pattern, replacement in _CONTRACTIONS:
        out = pattern.sub(replacement, out)
    out = _COMMA_DECIMAL.sub(r"\1.\2", out)
    out = _THOUSANDS.sub(lambda m: m.group(0).replace(",", ""), out)
    out = _GRID_X.sub(r"\1 by ", out)
    out = _THREE_D.sub(" threedim ", out)
    return _WORD_HYPHEN.sub(" ", out)


def scan(text: str) -> Scan:
    """Tokenise ``text`` and read its quantities (see the module docstring)."""
    raw = _TOKEN.findall(normalise(text))
    bad = next((w for w in raw if w in _NOT_NUMBERS), None)
    if bad is not None:
        raise CommandNotUnderstood(f"'{bad}' is not a number a drone can fly: every size, "
                                   "distance and angle must be a finite number")
    tokens = _numbers(raw)
    return Scan(text, tuple(tokens), tuple(_quantities(tokens)))


def _numbers(words: list[str]) -> list[Token]:
    """Replace digits, number words and fractions by number tokens."""
    out: list[Token] = []
    i = 0
    while i < len(words):
        read = _read_number(words, i)
        if read is None:
            out.append(Token(words[i]))
            i += 1
            continue
        value, i = read
        if not abs(value) <= MAX_NUMBER:
            raise CommandNotUnderstood(f"a number in the command is too large (the limit is "
                                       f"{MAX_NUMBER:g})")
        out.append(Token(NUMBER, value))
    return out


def _read_number(words: list[str], i: int) -> tuple[float, int] | None:
    """The number starting at ``words[i]`` and the index after it, or None."""
    w = words[i]
    nxt = words[i + 1] if i + 1 < len(words) else ""
    if w in ("a", "an", "another") and nxt in lx.ARTICLE_UNITS:
        return 1.0, i + 1
    if w in ("a", "an") and nxt in lx.SCALES:
        return _read_tail(words, *_read_words(words, i + 1))
    if w in ("a", "an") and nxt in lx.FRACTIONS:
        w, i, nxt = nxt, i + 1, words[i + 2] if i + 2 < len(words) else ""
    if w in lx.FRACTIONS and nxt in ("a", "an") and _at(words, i + 2) in lx.SCALES:
        whole, j = _read_words(words, i + 2)  # "half a dozen"
        return lx.FRACTIONS[w] * whole, j
    if w in lx.FRACTIONS:
        # "half a metre", "a third of a metre": the article belongs to the unit
        skip = 2 if nxt in ("a", "an") and _at(words, i + 2) in lx.UNITS else 1
        if nxt == "of" and _at(words, i + 2) in ("a", "an") and _at(words, i + 3) in lx.UNITS:
            skip = 3
        return lx.FRACTIONS[w], i + skip
    if _is_digits(w):
        value, j = float(w), i + 1
    elif w in lx.SMALL_NUMBERS or w in lx.TENS or w in lx.CONSTANTS or w in lx.SCALES:
        value, j = _read_words(words, i)
    else:
        return None
    return _read_tail(words, value, j)


def _read_words(words: list[str], i: int) -> tuple[float, int]:
    """Spelled-out whole numbers: "twenty five", "one hundred and twenty", "pi"."""
    if words[i] in lx.CONSTANTS:
        return lx.CONSTANTS[words[i]], i + 1
    total, current, j = 0.0, 0.0, i
    while j < len(words):
        w = words[j]
        if w in lx.SMALL_NUMBERS:
            current += lx.SMALL_NUMBERS[w]
        elif w in lx.TENS:
            current += lx.TENS[w]
        elif w in lx.SCALES:
            current = max(current, 1.0) * lx.SCALES[w]
            if lx.SCALES[w] >= 1000:
                total, current = total + current, 0.0
        elif w == "and" and _at(words, j - 1) in lx.SCALES and (
                _at(words, j + 1) in lx.SMALL_NUMBERS or _at(words, j + 1) in lx.TENS):
            pass  # "one hundred and twenty"; "between one and four" is two numbers
        else:
            break
        j += 1
    return total + current, j


def _read_tail(words: list[str], value: float, j: int) -> tuple[float, int]:
    """Fraction and decimal tails: "one and a half", "one point five", "2 pi", "pi / 2"."""
    if words[j:j + 3] in (["and", "a", "half"], ["and", "a", "quarter"]):
        return value + lx.FRACTIONS[words[j + 2]], j + 3
    if _at(words, j) == "point" and _at(words, j + 1) in lx.SMALL_NUMBERS:
        digits = ""
        while _at(words, j + 1) in lx.SMALL_NUMBERS and lx.SMALL_NUMBERS[words[j + 1]] < 10:
            digits += str(lx.SMALL_NUMBERS[words[j + 1]])
            j += 1
        return value + float("0." + digits), j + 1
    if _at(words, j) in ("quarter", "quarters", "half", "halves", "third", "thirds"):
        j += 1  # "three quarters of a metre": the article belongs to the unit
        skip = 2 if _at(words, j) == "of" and _at(words, j + 1) in ("a", "an") else 0
        return value * lx.FRACTIONS[words[j - 1].rstrip("s").replace("halve", "half")], j + skip
    if _at(words, j) == "pi":
        return value * lx.CONSTANTS["pi"], j + 1
    if _is_digits(_at(words, j)) and _at(words, j + 1) == "/" and _is_digits(_at(words, j + 2)):
        numerator, denominator = float(words[j]), float(words[j + 2])
        if 0 < numerator < denominator:
            return value + numerator / denominator, j + 3  # "2 1/2"
    if _at(words, j) == "/" and _is_digits(_at(words, j + 1)) and float(words[j + 1]) != 0:
        return value / float(words[j + 1]), j + 2
    return value, j


def _quantities(tokens: list[Token]) -> list[Quantity]:
    """Attach a unit (if one follows) to every number token."""
    out: list[Quantity] = []
    for i, tok in enumerate(tokens):
        if tok.value is None or (out and i < out[-1].end):
            continue
        unit = tokens[i + 1].text if i + 1 < len(tokens) else ""
        if unit == "in" and _inches(tokens, i + 2):
            unit = "inches"
        if unit not in lx.UNITS:
            out.append(Quantity(tok.value, None, i, i + 1))
            continue
        dim, factor = lx.UNITS[unit]
        value, end = tok.value, i + 2
        if _word_is(tokens, end, "and") and _token_is(tokens, end + 1, 0.5):
            value, end = value + 0.5, end + 2  # "a metre and a half"
        value, end = _compound(tokens, value * factor, end, factor)
        out.append(Quantity(value, dim, i, end, unit))
    return out


def _inches(tokens: list[Token], after: int) -> bool:
    """"18 in" is inches when nothing that "in" could introduce follows it."""
    nxt = tokens[after].text if after < len(tokens) else ""
    return nxt in _AFTER_INCHES or (nxt not in lx.FILLERS and nxt not in _IN_OBJECTS
                                    and not nxt.isalpha())


_AFTER_INCHES = {"", "and", "up", "down", "high", "tall", "wide", "across", "apart", "long",
                 "forward", "back", "left", "right", "higher", "lower", "radius", "then"}
_IN_OBJECTS = {"x", "y", "z", "a", "an", "the", "front", "place", "total", "each"}


def _compound(tokens: list[Token], value: float, end: int, factor: float) -> tuple[float, int]:
    """"5 ft 6 in", "1 m 20 cm": a smaller unit right after adds to the first."""
    if end + 1 >= len(tokens) or tokens[end].value is None:
        return value, end
    unit = tokens[end + 1].text
    if unit == "in":
        unit = "inches"
    smaller = lx.UNITS.get(unit)
    if smaller is None or smaller[0] != "length" or not smaller[1] < factor:
        return value, end
    return value + tokens[end].value * smaller[1], end + 2


def _word_is(tokens: list[Token], i: int, word: str) -> bool:
    return i < len(tokens) and tokens[i].text == word


def _token_is(tokens: list[Token], i: int, value: float) -> bool:
    return i < len(tokens) and tokens[i].value == value


def _at(words: list[str], i: int) -> str:
    return words[i] if 0 <= i < len(words) else ""


def _is_digits(word: str) -> bool:
    return bool(word) and (word[0].isdigit() or word[0] in "-.") and word not in ("-", ".")
