"""h-signatures: reduced words in the free group on the rays (thesis section 2.2.2).

A letter is a non-zero int: ``+(j+1)`` crosses ray j left to right, ``-(j+1)`` right to
left. A word is a tuple of letters.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

Word = tuple[int, ...]


def reduce_word(letters: Iterable[int]) -> Word:
    """Free reduction: cancel adjacent ``x, -x`` pairs until none is left."""
    stack: list[int] = []
    for x in letters:
        if stack and stack[-1] == -x:
            stack.pop()
        else:
            stack.append(x)
    return tuple(stack)


def inverse(word: Sequence[int]) -> Word:
    """The inverse word: letters reversed, exponents flipped (h(-gamma) = h(gamma)^-1)."""
    return tuple(-x for x in reversed(word))


def concat(a: Sequence[int], b: Sequence[int]) -> Word:
    """Group operation: the reduced concatenation ``a <> b``."""
    return reduce_word((*a, *b))


def cyclic_reduce(word: Sequence[int]) -> Word:
    """Reduce a closed loop's word: also cancel letters at the two ends (section 2.2.2)."""
    w = list(reduce_word(word))
    i, j = 0, len(w) - 1
    while i < j and w[i] == -w[j]:
        i += 1
        j -= 1
    return tuple(w[i:j + 1])


def canonical_cyclic(word: Sequence[int]) -> Word:
    """A canonical representative of a closed loop's class (cyclic words are equal up to rotation).

    The cyclically reduced word rotated to its lexicographically least rotation.
    """
    w = cyclic_reduce(word)
    if not w:
        return w
    return min(w[i:] + w[:i] for i in range(len(w)))


def hurewicz(word: Iterable[int], n: int) -> tuple[int, ...]:
    """The Hurewicz map h -> H (section 2.2.3): let the letters commute and count exponents."""
    H = [0] * n
    for x in word:
        H[abs(x) - 1] += 1 if x > 0 else -1
    return tuple(H)


def has_repeat(word: Iterable[int]) -> bool:
    """Whether some ray appears more than once (the thesis's non-looping rule forbids it)."""
    seen: set[int] = set()
    for x in word:
        if abs(x) in seen:
            return True
        seen.add(abs(x))
    return False


def format_word(word: Sequence[int]) -> str:
    """Human-readable word, e.g. ``r1+ r3- r2+``; the empty word is ``e``."""
    return " ".join(f"r{abs(x)}{'+' if x > 0 else '-'}" for x in word) or "e"


def parse_word(text: str) -> Word:
    """Parse ``r1+ r3- r2+`` or ``1,-3,2`` (``e`` or empty for the identity) into a reduced word.

    Raises
    ------
    ValueError
        When a token is neither form.
    """
    out: list[int] = []
    for tok in text.replace(",", " ").split():
        t = tok.strip()
        if t in ("e", "()"):
            continue
        if t.lower().startswith("r") and t[-1] in "+-":
            body, sign = t[1:-1], (1 if t[-1] == "+" else -1)
            if body.startswith("^"):
                body = body[1:]
        else:
            body, sign = t, 1
        value = int(body) * sign
        if value == 0:
            raise ValueError(f"letter {tok!r}: rays are numbered from 1")
        out.append(value)
    return reduce_word(out)


class WordTrie:
    """Interned reduced words: each word is an int id, and appending a letter is O(1).

    Appending ``x`` to ``w`` is ``parent(w)`` when ``w`` ends in ``-x`` and ``child(w, x)``
    otherwise. Id 0 is the empty word. Optionally records, per word, whether some ray
    appears twice (the non-looping rule).
    """

    def __init__(self, n_rays: int) -> None:
        self.n = n_rays
        self.parent: list[int] = [-1]
        self.last: list[int] = [0]
        self.depth: list[int] = [0]
        self.mask: list[int] = [0]
        self.repeat: list[bool] = [False]
        self._children: dict[int, int] = {}
        self._stride = 2 * n_rays + 1

    def __len__(self) -> int:
        return len(self.parent)

    def append(self, w: int, x: int) -> int:
        """Id of the reduced word ``w x``."""
        if self.last[w] == -x:
            return self.parent[w]
        key = w * self._stride + x + self.n
        c = self._children.get(key)
        if c is None:
            c = len(self.parent)
            bit = 1 << (abs(x) - 1)
            self.parent.append(w)
            self.last.append(x)
            self.depth.append(self.depth[w] + 1)
            self.mask.append(self.mask[w] | bit)
            self.repeat.append(self.repeat[w] or bool(self.mask[w] & bit))
            self._children[key] = c
        return c

    def extend(self, w: int, letters: Iterable[int]) -> int:
        """Id of ``w`` followed by every letter of ``letters``."""
        for x in letters:
            w = self.append(w, x)
        return w

    def intern(self, word: Iterable[int]) -> int:
        """Id of a word (reduced on the way)."""
        return self.extend(0, word)

    def word(self, w: int) -> Word:
        """The letters of word id ``w``."""
        out = []
        while w > 0:
            out.append(self.last[w])
            w = self.parent[w]
        return tuple(reversed(out))

    def vector(self, w: int) -> tuple[int, ...]:
        """Its H-signature (Hurewicz image)."""
        return hurewicz(self.word(w), self.n)


class VectorTable:
    """Interned H-signature vectors with the same ``append`` interface as ``WordTrie``."""

    def __init__(self, n_rays: int) -> None:
        self.n = n_rays
        zero = (0,) * n_rays
        self.vectors: list[tuple[int, ...]] = [zero]
        self._ids: dict[tuple[int, ...], int] = {zero: 0}
        self.repeat: list[bool] = [False]

    def __len__(self) -> int:
        return len(self.vectors)

    def append(self, w: int, x: int) -> int:
        """Id of the vector ``H(w) + e_x`` (signed unit vector of letter ``x``)."""
        v = list(self.vectors[w])
        v[abs(x) - 1] += 1 if x > 0 else -1
        return self._interned(tuple(v))

    def _interned(self, t: tuple[int, ...]) -> int:
        c = self._ids.get(t)
        if c is None:
            c = len(self.vectors)
            self.vectors.append(t)
            self._ids[t] = c
            self.repeat.append(bool(t) and (max(t) > 1 or min(t) < -1))
        return c

    def extend(self, w: int, letters: Iterable[int]) -> int:
        for x in letters:
            w = self.append(w, x)
        return w

    def intern_vector(self, vec: Sequence[int]) -> int:
        """Id of an explicit vector."""
        w = 0
        for j, a in enumerate(vec):
            for _ in range(abs(int(a))):
                w = self.append(w, (j + 1) if a > 0 else -(j + 1))
        return w

    def intern_direct(self, vec: Sequence[int]) -> int:
        """Id of an explicit vector, interned by itself in O(n rays) (``intern_vector`` also
        interns every vector on the way from zero, O(n |vec|_1): the compiled engine's results,
        whose search order does not depend on these ids, use this one)."""
        t = tuple(map(int, vec))
        if len(t) != self.n:
            raise ValueError(f"a vector of {len(t)} entries for {self.n} rays")
        return self._interned(t)

    def vector(self, w: int) -> tuple[int, ...]:
        return self.vectors[w]


class TwoSidedWords:
    """Interned reduced words with O(1) amortised prepend and append (both cached): the cable's
    word in the joint search, changed at both ends."""

    def __init__(self) -> None:
        self.words: list[tuple[int, ...]] = []
        self.ids: dict[tuple[int, ...], int] = {}
        self.pre: dict[tuple[int, tuple[int, ...]], int] = {}
        self.app: dict[tuple[int, tuple[int, ...]], int] = {}

    def intern(self, w: tuple[int, ...]) -> int:
        i = self.ids.get(w)
        if i is None:
            i = len(self.words)
            self.words.append(w)
            self.ids[w] = i
        return i

    def prepend(self, i: int, letters: tuple[int, ...]) -> int:
        k = (i, letters)
        r = self.pre.get(k)
        if r is None:
            r = self.pre[k] = self.intern(reduce_word((*letters, *self.words[i])))
        return r

    def append(self, i: int, letters: tuple[int, ...]) -> int:
        k = (i, letters)
        r = self.app.get(k)
        if r is None:
            r = self.app[k] = self.intern(reduce_word((*self.words[i], *letters)))
        return r
