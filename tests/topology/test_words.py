"""Unit tests of the word algebra (thesis section 2.2.2-2.2.3)."""

from topocli.topology.homotopy import (VectorTable, WordTrie, canonical_cyclic, concat, cyclic_reduce,
                                       format_word, has_repeat, hurewicz, inverse, parse_word, reduce_word)


def test_reduce_thesis_example():
    # Fig. 2.3(a): r1+ r2+ r3+ r2- r6+ r6- r5-  ->  r1+ r2+ r3+ r2- r5-
    assert reduce_word([1, 2, 3, -2, 6, -6, -5]) == (1, 2, 3, -2, -5)


def test_reduce_cascades():
    assert reduce_word([1, 2, -2, -1, 3]) == (3,)
    assert reduce_word([1, -1, 1, -1]) == ()


def test_inverse_and_concat():
    assert inverse((1, 3, -2)) == (2, -3, -1)
    w = (1, 2, 3, -2, -5)
    assert concat(w, inverse(w)) == ()
    assert inverse(concat((1, 2), (3,))) == concat(inverse((3,)), inverse((1, 2)))


def test_cyclic_reduce_thesis_eq_2_2_6():
    loop = concat((1, 2, 3, -2, -5), inverse((1, -6, -5)))
    assert loop == (1, 2, 3, -2, 6, -1)
    assert cyclic_reduce(loop) == (2, 3, -2, 6)


def test_canonical_cyclic_is_rotation_invariant():
    w = (2, 3, -2, 6)
    assert canonical_cyclic(w) == canonical_cyclic((3, -2, 6, 2)) == canonical_cyclic((6, 2, 3, -2))
    assert canonical_cyclic((1, 2)) != canonical_cyclic((2, -1))


def test_hurewicz_thesis_example():
    assert hurewicz((1, 2, 3, -2, -5), 6) == (1, 0, 1, 0, -1, 0)


def test_has_repeat():
    assert has_repeat((1, 2, -1))
    assert not has_repeat((1, 2, -3))


def test_parse_and_format_round_trip():
    assert parse_word("r1+ r3- r2+") == (1, -3, 2)
    assert parse_word("1,-3,2") == (1, -3, 2)
    assert parse_word("e") == ()
    assert format_word((1, -3, 2)) == "r1+ r3- r2+"
    assert format_word(()) == "e"


def test_trie_append_is_reduction():
    t = WordTrie(3)
    a = t.intern((1, 2))
    assert t.append(a, -2) == t.intern((1,))
    assert t.append(t.append(a, 3), -3) == a
    assert t.word(t.append(a, 3)) == (1, 2, 3)
    assert t.intern(()) == 0
    assert t.repeat[t.intern((1, 2, -1))] and not t.repeat[t.intern((1, 2, 3))]


def test_vector_table_matches_hurewicz():
    t = VectorTable(3)
    w = t.extend(0, (1, 2, -1, 3, 3))
    assert t.vector(w) == hurewicz((1, 2, -1, 3, 3), 3) == (0, 1, 2)
    assert t.repeat[w]
    assert t.intern_vector((0, 1, 2)) == w
