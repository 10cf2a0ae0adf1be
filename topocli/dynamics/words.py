"""Word updates for re-planning (thesis 6.5.2, eq. 6.5.27-6.5.28), as pure functions.

Conventions are ``topocli.separate``'s: the cable runs from robot 1 to robot 2 and paths from
each robot's current position, so the final cable's word is ``h1^-1 . g_c . h2``
(``separate.conditions.final_cable_word``). The thesis writes the same relation with the robots'
roles exchanged (``g_sc = (g_2^b)^-1 g_c g_1^a``); its 6.5.27 becomes, for every split
``g_c = f_c . b_c`` and ``g_sc = f_sc . b_sc``,

``h1 = f_c . f_sc^-1``,  ``h2 = b_c^-1 . b_sc``,

and 6.5.28 reads ``h1^-1 g_c h2 = f_sc f_c^-1 f_c b_c b_c^-1 b_sc = g_sc``.
"""

from __future__ import annotations

from collections.abc import Sequence

from topocli.topology.homotopy import Word, concat, inverse, reduce_word


def swap_adjacent_letters(word: Sequence[int], a: int, b: int) -> Word:
    """Interchange the letters of rays ``a`` and ``b`` (1-based) wherever they stand side by side.

    This is the thesis's update when the reference points of objects a and b exchange their
    order across the rays (6.5.2): e.g. ``(+a, +b) -> (+b, +a)``. Runs of more than two letters
    are handled pairwise from the left, each pair swapped once.
    """
    w = list(word)
    i = 0
    while i < len(w) - 1:
        if {abs(w[i]), abs(w[i + 1])} == {a, b}:
            w[i], w[i + 1] = w[i + 1], w[i]
            i += 2
        else:
            i += 1
    return reduce_word(w)


def adjacent_transpositions(old: Sequence[int], new: Sequence[int]) -> list[tuple[int, int]]:
    """The swaps of neighbours that turn the ray order ``old`` into ``new`` (bubble sort), as
    pairs of 0-based ray indices, in the order they happen."""
    pos = {r: i for i, r in enumerate(new)}
    cur = list(old)
    swaps: list[tuple[int, int]] = []
    changed = True
    while changed:
        changed = False
        for i in range(len(cur) - 1):
            if pos[cur[i]] > pos[cur[i + 1]]:
                swaps.append((cur[i], cur[i + 1]))
                cur[i], cur[i + 1] = cur[i + 1], cur[i]
                changed = True
    return swaps


def apply_order_change(word: Sequence[int], old: Sequence[int], new: Sequence[int]) -> Word:
    """``word`` after the rays' lateral order went from ``old`` to ``new`` (0-based indices)."""
    w = tuple(word)
    for a, b in adjacent_transpositions(old, new):
        w = swap_adjacent_letters(w, a + 1, b + 1)
    return w


def splits(word: Sequence[int]) -> list[tuple[Word, Word]]:
    """All ``len(word) + 1`` ways to write ``word = front . back``."""
    w = tuple(word)
    return [(w[:i], w[i:]) for i in range(len(w) + 1)]


def replan_words(cable: Sequence[int], target: Sequence[int]) -> list[tuple[Word, Word]]:
    """Robot words ``(h1, h2)`` that carry the cable of word ``cable`` (g_c) to ``target``
    (g_sc), eq. 6.5.27 for every pair of splits; duplicates removed, order kept."""
    out: list[tuple[Word, Word]] = []
    seen: set[tuple[Word, Word]] = set()
    for f_c, b_c in splits(cable):
        for f_sc, b_sc in splits(target):
            pair = (concat(f_c, inverse(f_sc)), concat(inverse(b_c), b_sc))
            if pair not in seen:
                seen.add(pair)
                out.append(pair)
    return out
