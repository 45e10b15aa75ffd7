"""Block letters and digits drawn by drones: ``letter(n, text=..., height=...)``.

Each glyph is a few polylines on a 4 × 6 grid (u to the right, v up, both 0 at the bottom
left); glyphs are 4 wide with 2 between them, a space is a blank glyph. The text lies flat
in the local XY plane like the other flat shapes: v (up the glyph) along +X and reading
direction along −Y, so that when the layout stands it up in the default vertical plane
(``plane="vertical"``: local +X up) the operator, who stands behind the swarm looking
along +X with +Y on the left, reads it left to right, not mirrored. Seen from above it
reads with +X at the top of the page; in the plane ``axis="y"`` it reads from the +Y side.
"""

from __future__ import annotations

import numpy as np

from skysim.formations.primitives import apportion, count, flat, positive

GLYPH_WIDTH, GLYPH_HEIGHT, GLYPH_GAP = 4.0, 6.0, 2.0
"""A glyph's box and the gap to the next one, grid units."""

_O = [(1, 0), (0, 1), (0, 5), (1, 6), (3, 6), (4, 5), (4, 1), (3, 0), (1, 0)]
_P = [(0, 0), (0, 6), (3, 6), (4, 5), (4, 4), (3, 3), (0, 3)]
# Strokes meet only where at most one of them passes through (the others end there), so that
# two drones never land on the same point.
STROKES: dict[str, list[list[tuple[float, float]]]] = {
    "A": [[(0, 0), (0, 4), (2, 6), (4, 4), (4, 0)], [(0, 3), (4, 3)]],
    "B": [[(0, 0), (0, 6), (3, 6), (4, 5), (4, 4), (3, 3), (4, 2), (4, 1), (3, 0), (0, 0)],
          [(0, 3), (3, 3)]],
    "C": [[(4, 5), (3, 6), (1, 6), (0, 5), (0, 1), (1, 0), (3, 0), (4, 1)]],
    "D": [[(0, 0), (0, 6), (3, 6), (4, 5), (4, 1), (3, 0), (0, 0)]],
    "E": [[(4, 6), (0, 6), (0, 0), (4, 0)], [(0, 3), (3, 3)]],
    "F": [[(4, 6), (0, 6), (0, 0)], [(0, 3), (3, 3)]],
    "G": [[(4, 5), (3, 6), (1, 6), (0, 5), (0, 1), (1, 0), (3, 0), (4, 1), (4, 3), (2, 3)]],
    "H": [[(0, 0), (0, 6)], [(4, 0), (4, 6)], [(0, 3), (4, 3)]],
    "I": [[(1, 6), (3, 6)], [(2, 6), (2, 0)], [(1, 0), (3, 0)]],
    "J": [[(4, 6), (4, 1), (3, 0), (1, 0), (0, 1), (0, 2)]],
    "K": [[(0, 0), (0, 3)], [(0, 3), (0, 6)], [(4, 6), (0, 3), (4, 0)]],
    "L": [[(0, 6), (0, 0), (4, 0)]],
    "M": [[(0, 0), (0, 6), (2, 3), (4, 6), (4, 0)]],
    "N": [[(0, 0), (0, 6), (4, 0), (4, 6)]],
    "O": [_O],
    "P": [_P],
    "Q": [_O, [(2, 2), (3.5, 0.5)], [(3.5, 0.5), (4, 0)]],
    "R": [_P, [(2, 3), (4, 0)]],
    "S": [[(4, 5), (3, 6), (1, 6), (0, 5), (0, 4), (1, 3), (3, 3), (4, 2), (4, 1), (3, 0),
           (1, 0), (0, 1)]],
    "T": [[(0, 6), (4, 6)], [(2, 6), (2, 0)]],
    "U": [[(0, 6), (0, 1), (1, 0), (3, 0), (4, 1), (4, 6)]],
    "V": [[(0, 6), (2, 0), (4, 6)]],
    "W": [[(0, 6), (1, 0), (2, 3), (3, 0), (4, 6)]],
    "X": [[(0, 0), (2, 3), (4, 6)], [(4, 0), (2, 3)], [(2, 3), (0, 6)]],
    "Y": [[(0, 6), (2, 3), (4, 6)], [(2, 3), (2, 0)]],
    "Z": [[(0, 6), (4, 6), (0, 0), (4, 0)]],
    "0": [_O, [(1, 1), (3, 5)]],
    "1": [[(1, 5), (2, 6), (2, 0)], [(1, 0), (3, 0)]],
    "2": [[(0, 5), (1, 6), (3, 6), (4, 5), (4, 4), (0, 0), (4, 0)]],
    "3": [[(0, 5), (1, 6), (3, 6), (4, 5), (4, 4), (3, 3), (4, 2), (4, 1), (3, 0), (1, 0),
           (0, 1)], [(1, 3), (3, 3)]],
    "4": [[(3, 0), (3, 2)], [(3, 2), (3, 6), (0, 2), (4, 2)]],
    "5": [[(4, 6), (0, 6), (0, 3), (3, 3), (4, 2), (4, 1), (3, 0), (1, 0), (0, 1)]],
    "6": [[(3, 6), (1, 6), (0, 5), (0, 1), (1, 0), (3, 0), (4, 1), (4, 2), (3, 3), (0, 3)]],
    "7": [[(0, 6), (4, 6), (1, 0)]],
    "8": [[(1, 3), (0, 4), (0, 5), (1, 6), (3, 6), (4, 5), (4, 4), (3, 3), (1, 3)],
          [(1, 3), (0, 2), (0, 1), (1, 0), (3, 0), (4, 1), (4, 2), (3, 3)]],
    "9": [[(4, 3), (1, 3), (0, 4), (0, 5), (1, 6), (3, 6), (4, 5), (4, 1), (3, 0), (1, 0)]],
    " ": [],
}
"""Glyph -> polylines of (u, v) grid points."""


def letter(n: int, *, text: str, height: float = 2.0) -> np.ndarray:
    """``n`` points drawing ``text`` in block capitals ``height`` m tall (see the module).

    text: capital letters A–Z (lower case is taken as upper), digits 0–9 and spaces, at
    least one drawable character. The drones are shared out over the strokes of all glyphs
    in proportion to stroke length (largest remainder), each stroke's drones at the middles
    of equal steps along it (so never on a stroke's ends); few drones leave short strokes
    out. Centred on the text's box: ``height`` m along X and ``(6 × chars − 2) / 6 × height``
    m along Y, the first character at +Y.
    """
    n, scale = count(n), positive("height", height) / GLYPH_HEIGHT
    uv = _along(_polylines(text), n)
    chars = len(text)
    centre = [(chars * (GLYPH_WIDTH + GLYPH_GAP) - GLYPH_GAP) / 2.0, GLYPH_HEIGHT / 2.0]
    uv = uv - centre
    return flat(scale * np.column_stack([uv[:, 1], -uv[:, 0]]))


def _along(lines: list[np.ndarray], n: int) -> np.ndarray:
    """(n, 2) points on the polylines, shared in proportion to length, mid-step on each."""
    segments = np.concatenate([np.stack([line[:-1], line[1:]], axis=1) for line in lines])
    seg_length = np.linalg.norm(segments[:, 1] - segments[:, 0], axis=1)
    line_of = np.repeat(np.arange(len(lines)), [len(line) - 1 for line in lines])
    line_length = np.bincount(line_of, weights=seg_length)
    per = apportion(n, line_length)
    which = np.repeat(np.arange(len(lines)), per)
    k = np.arange(n) - np.repeat(np.cumsum(per) - per, per)
    cum = np.concatenate([[0.0], np.cumsum(seg_length)])  # along all strokes, end to end
    start = cum[np.concatenate([[0], np.cumsum([len(line) - 1 for line in lines])[:-1]])]
    s = start[which] + line_length[which] * (k + 0.5) / per[which]
    seg = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(segments) - 1)
    t = ((s - cum[seg]) / seg_length[seg])[:, None]
    return segments[seg, 0] + t * (segments[seg, 1] - segments[seg, 0])


def _polylines(text: str) -> list[np.ndarray]:
    """Every stroke of ``text`` as a (P, 2) array of (u, v) grid points, glyphs placed."""
    if not isinstance(text, str) or not text.strip():
        raise ValueError(f"the text to draw must be letters or digits, got {text!r}")
    unknown = sorted({c for c in text.upper() if c not in STROKES})
    if unknown:
        raise ValueError(f"cannot draw {', '.join(map(repr, unknown))}: only the letters "
                         "A–Z, digits 0–9 and spaces")
    return [np.array(stroke, dtype=np.float64) + [i * (GLYPH_WIDTH + GLYPH_GAP), 0.0]
            for i, c in enumerate(text.upper()) for stroke in STROKES[c]]


__all__ = ["GLYPH_GAP", "GLYPH_HEIGHT", "GLYPH_WIDTH", "STROKES", "letter"]
