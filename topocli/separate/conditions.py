"""Propositions 6.3.1 and 6.3.2 on words and vectors.

Conventions used throughout ``topocli.separate``:

* The cable polyline runs from robot 1 to robot 2; ``h(C)`` is the reduced word of that
  orientation.
* Robot paths ``tau1``, ``tau2`` run from each robot's start to its final position. The
  final cable ``C'`` (robot 1 to robot 2) is then homotopic to ``-tau1 . C . tau2``, so
  ``h(C') = h(tau1)^-1 h(C) h(tau2)``; equivalently (Prop. 6.3.2) the closed loop
  ``C . tau2 . -C' . -tau1`` has the empty word.
* The boundary arc runs from robot 2's final position down its goal edge, along the bottom
  edge and up robot 1's goal edge, closing ``C'`` into a loop. With the default upward rays it
  crosses no ray (``H = 0``), as in section 6.4.
* Separation (Prop. 6.3.1) is read off ``H(C' + arc)`` in the ray form: the enclosed colour all
  ``+1`` or all ``-1``, every other object ``0``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

from topocli.topology.homotopy import Word, concat, inverse

Enclose = Literal["red", "blue", "either"]


def final_cable_word(cable: Sequence[int], h1: Sequence[int], h2: Sequence[int]) -> Word:
    """The final cable's word ``h(tau1)^-1 h(C) h(tau2)`` (Prop. 6.3.2 solved for ``h(C')``).

    Parameters
    ----------
    cable
        ``h(C)`` of the initial cable (robot 1 to robot 2).
    h1, h2
        Words of the two robot paths (start to final position).
    """
    return concat(concat(inverse(h1), cable), h2)


def carries(cable: Sequence[int], h1: Sequence[int], h2: Sequence[int], final: Sequence[int]) -> bool:
    """Proposition 6.3.2: do paths of words ``h1``, ``h2`` carry cable ``C`` to ``C'``?

    True iff ``h(C) h(tau2) h(C')^-1 h(tau1)^-1`` reduces to the empty word.
    """
    loop = concat(concat(concat(cable, h2), inverse(final)), inverse(h1))
    return loop == ()


def separating_targets(kinds: Sequence[str], enclose: Enclose) -> list[tuple[int, ...]]:
    """Every H vector that Prop. 6.3.1 accepts: the enclosed colour all +1 or all -1, the rest 0.

    ``kinds[i]`` is ``"red"``, ``"blue"`` or anything else (never enclosed).
    """
    out: list[tuple[int, ...]] = []
    colours = ("red", "blue") if enclose == "either" else (enclose,)
    for colour in colours:
        if not any(k == colour for k in kinds):
            continue
        for sign in (1, -1):
            out.append(tuple(sign if k == colour else 0 for k in kinds))
    return out


def separates(H: Sequence[int], kinds: Sequence[str], enclose: Enclose) -> str | None:
    """Proposition 6.3.1 on the closed loop's vector ``H``: the colour it encloses, or None.

    Parameters
    ----------
    H
        H-signature of ``C' + boundary arc`` (one entry per object).
    kinds
        Colour of each object.
    enclose
        Which colour may be enclosed.
    """
    colours = ("red", "blue") if enclose == "either" else (enclose,)
    for colour in colours:
        inside = [h for h, k in zip(H, kinds) if k == colour]
        outside = [h for h, k in zip(H, kinds) if k != colour]
        if inside and (all(h == 1 for h in inside) or all(h == -1 for h in inside)) \
                and all(h == 0 for h in outside):
            return colour
    return None
