"""A trigram language model in ARPA format, built from the training sentences at run time.

Absolute discounting with back-off (Ney et al. 1994): each seen n-gram keeps its count
minus D; the mass taken is given to the lower order through the back-off weight, so every
vocabulary word stays reachable while the planner's sentences are strongly preferred.
Unigrams are add-one smoothed over the whole vocabulary (words of the planner's tables that
no sentence uses included).
"""

from __future__ import annotations

import math
from collections import Counter, defaultdict
from collections.abc import Iterable

DISCOUNT = 0.5
"""Absolute discount D subtracted from every bigram and trigram count."""
BOS, EOS = "<s>", "</s>"
Gram = tuple[str, ...]


def count_ngrams(sentences: Iterable[str], order: int = 3) -> list[Counter[Gram]]:
    """counts[k][gram] for grams of k + 1 words, sentence ends marked with <s> and </s>."""
    counts: list[Counter[Gram]] = [Counter() for _ in range(order)]
    for sentence in sentences:
        words = (BOS, *sentence.split(), EOS)
        for k in range(order):
            for i in range(len(words) - k):
                counts[k][words[i:i + k + 1]] += 1
    return counts


def build_arpa(sentences: Iterable[str], vocabulary: Iterable[str], order: int = 3) -> str:
    """ARPA text of a back-off ``order``-gram model over ``vocabulary`` plus the sentences'
    words."""
    counts = count_ngrams(sentences, order)
    vocab = sorted({*vocabulary, *(g[0] for g in counts[0])} - {BOS})
    total = sum(c for g, c in counts[0].items() if g[0] != BOS)
    probs: list[dict[Gram, float]] = [
        {(w,): (counts[0][(w,)] + 1) / (total + len(vocab)) for w in vocab}]
    for k in range(1, order):
        history: Counter[Gram] = Counter()
        for gram, c in counts[k].items():
            history[gram[:-1]] += c
        probs.append({g: (c - DISCOUNT) / history[g[:-1]] for g, c in counts[k].items()})
    backoff = [_backoffs(probs, k) for k in range(order - 1)]
    return _arpa_text(probs, backoff)


def _lower(probs: list[dict[Gram, float]], backoff: list[dict[Gram, float]], gram: Gram,
           ) -> float:
    """p(gram[-1] | gram[:-1]) by the model of order len(gram), backing off as needed."""
    k = len(gram) - 1
    if gram in probs[k]:
        return probs[k][gram]
    return backoff[k - 1].get(gram[:-1], 1.0) * _lower(probs, backoff, gram[1:])


def _backoffs(probs: list[dict[Gram, float]], k: int) -> dict[Gram, float]:
    """Back-off weights of the histories of length k + 1 (normalising the left-over mass)."""
    seen: dict[Gram, list[Gram]] = defaultdict(list)
    for gram in probs[k + 1]:
        seen[gram[:-1]].append(gram)
    lower_backoff = [_backoffs(probs, j) for j in range(k)]
    weights: dict[Gram, float] = {}
    for history, grams in seen.items():
        kept = sum(probs[k + 1][g] for g in grams)
        lower = sum(_lower(probs, lower_backoff, g[1:]) for g in grams)
        weights[history] = (1.0 - kept) / max(1.0 - lower, 1e-9)
    return weights


def _arpa_text(probs: list[dict[Gram, float]], backoff: list[dict[Gram, float]]) -> str:
    sizes = [len(p) + (1 if k == 0 else 0) for k, p in enumerate(probs)]
    lines = ["\\data\\", *(f"ngram {k + 1}={n}" for k, n in enumerate(sizes)), ""]
    for k, table in enumerate(probs):
        lines.append(f"\\{k + 1}-grams:")
        if k == 0:
            lines.append(f"-99.0000 {BOS} {math.log10(backoff[0].get((BOS,), 1.0)):.4f}")
        for gram in sorted(table):
            row = f"{math.log10(table[gram]):.4f} {' '.join(gram)}"
            if k < len(backoff):
                row += f" {math.log10(max(backoff[k].get(gram, 1.0), 1e-99)):.4f}"
            lines.append(row)
        lines.append("")
    lines.append("\\end\\")
    return "\n".join(lines) + "\n"
