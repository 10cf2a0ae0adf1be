"""VectorTable: interning an explicit vector directly gives the vector that letter-by-letter
interning gives, without interning the vectors on the way."""

import pytest

from topocli.topology.homotopy import VectorTable


def test_direct_interning_equals_letter_by_letter():
    walk, direct = VectorTable(4), VectorTable(4)
    for vec in [(0, 0, 0, 0), (2, -1, 0, 3), (0, 0, -4, 0), (2, -1, 0, 3)]:
        assert walk.vector(walk.intern_vector(vec)) == direct.vector(direct.intern_direct(vec)) == vec
    assert direct.intern_direct((2, -1, 0, 3)) == direct.intern_direct([2, -1, 0, 3])
    assert len(direct) == 3 < len(walk)  # zero and the two other distinct vectors only
    assert direct.repeat[direct.intern_direct((2, -1, 0, 3))] and not direct.repeat[0]


def test_direct_interning_checks_the_length():
    with pytest.raises(ValueError):
        VectorTable(3).intern_direct((1, 0))
