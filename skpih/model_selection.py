"""Cross-validation for open-set recognition: error types left out of training.

:class:`LeaveTypesOut` is a scikit-learn CV splitter whose test folds hold
corrections of known types *and* every correction of types the training
fold never saw, so that a search (``GridSearchCV``) can reward a novelty
threshold; score it with :func:`skpih.metrics.open_set_scorer`.
"""

from numbers import Integral, Real

import numpy as np
from sklearn.model_selection import BaseCrossValidator
from sklearn.utils import check_random_state
from sklearn.utils.validation import check_array, column_or_1d

__all__ = ["LeaveTypesOut"]


class LeaveTypesOut(BaseCrossValidator):
    """Shuffled splits that leave whole error types out of training.

    In every split, ``n_types`` error types are left out: none of their
    corrections is in the training fold, all of them are in the test fold.
    Of every other (known) type, a fraction ``test_size`` of the corrections
    is held out into the test fold too, the rest is the training fold. A
    classifier with novelty detection should then label the left-out types'
    corrections novel and the known ones with their type, which
    :func:`skpih.metrics.open_set_scorer` scores.

    The left-out types rotate: the types are visited in a random order
    (a new one after every round), ``n_types`` per split and never twice in
    one split, so with ``n_types=1`` and ``n_splits`` equal to the number
    of types every type is left out exactly once.

    Parameters
    ----------
    n_types : int, default=1
        Error types left out of training in every split; at least one type
        must remain known.
    n_splits : int, default=5
        Number of splits.
    test_size : float or int, default=0.3
        Held-out corrections of each known type: a float in (0, 1) is the
        fraction, ``round(test_size * n)`` of a type's ``n`` corrections; an
        int the number. Either way, at least one and at most ``n - 1``.
    random_state : int, RandomState instance or None, default=None
        Seeds the order of the left-out types and the held-out corrections.
        Pass an int for the same splits at every call of :meth:`split`.

    See Also
    --------
    skpih.metrics.open_set_scorer : The scorer for these splits.
    sklearn.model_selection.StratifiedShuffleSplit : Shuffled splits that
        keep every type in training.

    Notes
    -----
    Labels follow ``y``; ``groups`` is accepted for the scikit-learn API and
    ignored. Types with a single correction cannot be split into training
    and test corrections: they raise a ``ValueError`` naming them.

    Examples
    --------
    >>> import numpy as np
    >>> from skpih.model_selection import LeaveTypesOut
    >>> y = np.repeat(["a", "b", "c"], 4)
    >>> cv = LeaveTypesOut(n_splits=3, test_size=0.25, random_state=0)
    >>> for train, test in cv.split(np.zeros(len(y)), y):
    ...     print("known:", *np.unique(y[train]), "| left out:",
    ...           *np.setdiff1d(y[test], y[train]), "| test size:", len(test))
    known: a b | left out: c | test size: 6
    known: a c | left out: b | test size: 6
    known: b c | left out: a | test size: 6
    """

    def __init__(self, *, n_types=1, n_splits=5, test_size=0.3,
                 random_state=None):
        self.n_types = n_types
        self.n_splits = n_splits
        self.test_size = test_size
        self.random_state = random_state

    def get_n_splits(self, X=None, y=None, groups=None):
        """Number of splits, ``n_splits``.

        Parameters
        ----------
        X, y, groups : object
            Ignored; for the scikit-learn API.

        Returns
        -------
        n_splits : int
        """
        self._check_parameters()
        return int(self.n_splits)

    def split(self, X, y, groups=None):
        """Indices of the training and test folds.

        Parameters
        ----------
        X : sequence of length n_trajectories
            The trajectories (only their number is used).
        y : array-like of shape (n_trajectories,)
            Error type of each trajectory.
        groups : object, default=None
            Ignored.

        Yields
        ------
        train : ndarray of int
            Training indices, sorted: corrections of the known types.
        test : ndarray of int
            Test indices, sorted: the held-out corrections of the known
            types and every correction of the left-out types.
        """
        self._check_parameters()
        y = column_or_1d(check_array(y, ensure_2d=False, dtype=None), warn=True)
        if len(X) != len(y):
            raise ValueError(
                f"X and y have different lengths: {len(X)} trajectories, "
                f"{len(y)} labels."
            )
        types, codes = np.unique(y, return_inverse=True)
        if self.n_types >= types.size:
            raise ValueError(
                f"n_types={self.n_types} leaves no known type: y has "
                f"{types.size} error type(s); n_types must be at most "
                f"{types.size - 1}."
            )
        counts = np.bincount(codes)
        single = types[counts < 2]
        if single.size:
            raise ValueError(
                "every error type needs at least 2 corrections (one to train "
                f"on, one to test); {single.tolist()!r} "
                f"{'has' if single.size == 1 else 'have'} 1."
            )
        rng = check_random_state(self.random_state)
        pool = []  # the types still to leave out in this round, in order
        for _ in range(self.n_splits):
            left_out = []
            while len(left_out) < self.n_types:
                fresh = [i for i, t in enumerate(pool) if t not in left_out]
                if not fresh:  # the next round, after what is left of this one
                    pool += rng.permutation(types.size).tolist()
                    continue
                left_out.append(pool.pop(fresh[0]))
            yield self._fold(codes, counts, left_out, rng)

    def _fold(self, codes, counts, left_out, rng):
        is_test = np.isin(codes, left_out)
        for t in np.setdiff1d(np.arange(counts.size), left_out):
            members = np.flatnonzero(codes == t)
            is_test[rng.permutation(members)[:self._n_test(counts[t])]] = True
        return np.flatnonzero(~is_test), np.flatnonzero(is_test)

    def _n_test(self, n):
        if isinstance(self.test_size, Integral):
            k = int(self.test_size)
        else:
            k = int(round(self.test_size * n))
        return min(max(k, 1), n - 1)

    def _check_parameters(self):
        for name in ("n_types", "n_splits"):
            value = getattr(self, name)
            if not isinstance(value, Integral) or isinstance(value, bool) or value < 1:
                raise ValueError(f"{name} must be an int >= 1, got {value!r}.")
        size = self.test_size
        valid = (
            isinstance(size, Integral) and not isinstance(size, bool) and size >= 1
        ) or (
            isinstance(size, Real) and not isinstance(size, (Integral, bool))
            and 0 < size < 1
        )
        if not valid:
            raise ValueError(
                "test_size must be a float in (0, 1) (a fraction of each known "
                f"type's corrections) or an int >= 1, got {size!r}."
            )
