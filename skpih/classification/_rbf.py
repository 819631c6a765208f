"""The nearest-prototype classifier on RBF weights (the paper's Eq. 1 + 2)."""

from .._utils.validation import to_user_order
from ._comparisons import RBFComparison
from ._docs import fill
from ._prototypes import _PrototypeClassifier


class RBFWeightClassifier(_PrototypeClassifier):
    __doc__ = fill("""Nearest-prototype classifier on RBF weights (paper Eq. 1 + 2).

    Prototypes are computed as in :class:`DBAPrototypeClassifier`; each
    prototype and each query is then encoded as ``n_kernels`` RBF weights
    (:func:`skpih.rbf.rbf_encode`) and compared with
    ``SM_RBF,p + orientation_weight * SM_RBF,o`` (paper Eq. 1 + Eq. 2,
    :func:`skpih.metrics.rbf_weight.cdist_rbf_weight`); position-only data
    use Eq. 1 alone, generic channels the Euclidean distance of the weights.
    The weights are compared with numpy (no threads); the DTW of DBA,
    k-means and :meth:`predict_prefix` (per-axis DTW) runs on one thread.

    Parameters
    ----------%(averaging)s%(metric_params)s
    n_kernels : int, default=25
        Number of RBF kernels of the path encoding (the paper: 25); the
        weights compared are theirs. More kernels than a trajectory's
        samples are allowed (an exact fit, at the same cost). ``None`` is
        refused: without kernels there are no weights to compare (use
        :class:`DBAPrototypeClassifier` with ``n_kernels=None`` and
        ``n_waypoints=None`` to compare trajectories as given).
    n_waypoints : int, default=150
        Waypoints of each prototype (the paper: 150), in ``prototypes_``;
        ``None`` is refused (see ``n_kernels``).%(novelty)s%(novelty_score)s%(temperature)s%(data)s%(execution)s

    Attributes
    ----------%(attributes)s
    prototype_weights_ : ndarray of shape (n_prototypes, n_kernels, n_channels)
        RBF weights of the prototypes (poses in ``quaternion_order``).
%(notes)s
    Multi-modal classes are clustered under per-axis DTW.

    See Also
    --------
    DBAPrototypeClassifier : prototypes compared by DTW.

    Examples
    --------
    >>> import numpy as np
    >>> from skpih.classification import RBFWeightClassifier
    >>> rng = np.random.default_rng(0)
    >>> t = np.linspace(0.0, 1.0, 40)
    >>> def curve(k): return np.column_stack(
    ...     [np.cos(k * t), np.sin(k * t), t]) + 0.01 * rng.standard_normal((40, 3))
    >>> X = [curve(1) for _ in range(3)] + [curve(3) for _ in range(3)]
    >>> y = [0, 0, 0, 1, 1, 1]
    >>> clf = RBFWeightClassifier(n_kernels=10, n_waypoints=30).fit(X, y)
    >>> clf.prototype_weights_.shape
    (2, 10, 3)
    >>> clf.predict([curve(1), curve(3)]).tolist()
    [0, 1]
    """)

    def __init__(
        self,
        *,
        averaging="dba",
        averaging_params=None,
        n_prototypes_per_class=1,
        max_prototypes_per_class=3,
        metric_params=None,
        n_kernels=25,
        n_waypoints=150,
        novelty_threshold=None,
        novelty_alpha=0.05,
        novelty_score="neighbors",
        temperature="auto",
        layout="auto",
        quaternion_order="wxyz",
        sampling_rate=100.0,
        random_state=None,
        memory=None,
    ):
        self.averaging = averaging
        self.averaging_params = averaging_params
        self.n_prototypes_per_class = n_prototypes_per_class
        self.max_prototypes_per_class = max_prototypes_per_class
        self.metric_params = metric_params
        self.n_kernels = n_kernels
        self.n_waypoints = n_waypoints
        self.novelty_threshold = novelty_threshold
        self.novelty_alpha = novelty_alpha
        self.novelty_score = novelty_score
        self.temperature = temperature
        self.layout = layout
        self.quaternion_order = quaternion_order
        self.sampling_rate = sampling_rate
        self.random_state = random_state
        self.memory = memory

    def _check_params(self):
        if self.n_kernels is None or self.n_waypoints is None:
            raise ValueError(
                "RBFWeightClassifier compares the weights of n_kernels RBF "
                "kernels and averages prototypes of n_waypoints waypoints, so "
                "it cannot turn resampling off: n_kernels and n_waypoints "
                f"must be integers, got n_kernels={self.n_kernels!r} and "
                f"n_waypoints={self.n_waypoints!r}. To compare trajectories "
                "as given, use DBAPrototypeClassifier(n_kernels=None, "
                "n_waypoints=None).")
        super()._check_params()

    def _comparison(self):
        return RBFComparison(
            n_kernels=self.n_kernels, parametrization=self._parametrization(),
            orientation_weight=float(
                self._metric_params()["orientation_weight"]))

    def _assemble(self):
        super()._assemble()
        self.prototype_weights_ = (
            to_user_order(self._embedded, self.quaternion_order)
            if self.layout_ == "pose" else self._embedded.copy())
