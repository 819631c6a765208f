"""Edges of the experiment's protocol: the prefixes of early recognition."""

import numpy as np
import pytest

from skpih.experiments._protocol import PREFIX_FRACTIONS, prefix


@pytest.mark.parametrize("n, fraction, expected", [
    (10, 0.25, 2),   # round(2.5) = 2 (to even)
    (10, 0.1, 2),    # one sample is raised to the two a prefix needs
    (10, 0.149, 2),  # round(1.49) = 1, raised to 2
    (10, 0.35, 4),   # round(3.5) = 4
    (10, 1.0, 10),
    (2, 0.25, 2),
    (1, 0.25, 1),    # never longer than the trajectory
])
def test_a_prefix_holds_the_rounded_fraction_and_at_least_two_samples(
        n, fraction, expected):
    trajectory = np.arange(3.0 * n).reshape(n, 3)
    out = prefix(trajectory, fraction)
    assert out.shape == (expected, 3)
    np.testing.assert_array_equal(out, trajectory[:expected])


def test_the_whole_correction_is_the_last_fraction():
    assert PREFIX_FRACTIONS[-1] == 1.0
    assert list(PREFIX_FRACTIONS) == sorted(PREFIX_FRACTIONS)
