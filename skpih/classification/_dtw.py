"""The nearest-prototype classifier under DTW (the paper's DTW method)."""

from .._utils.params import METRIC
from ._comparisons import DTWComparison
from ._docs import fill
from ._prototypes import _PrototypeClassifier


class DBAPrototypeClassifier(_PrototypeClassifier):
    __doc__ = fill("""Nearest-prototype classifier under DTW (the paper's DTW method).

    Each class is averaged into a prototype of ``n_waypoints`` waypoints
    (DBA by default); a query is labelled with the class of its nearest
    prototype under ``metric``, by default the per-axis DTW of Eq. 3, which
    with DBA averaging is the paper's best configuration (100 % accuracy
    on its data). The class is named after its default averaging but
    defined by its comparison: prototypes and queries are compared by a
    DTW-family distance, whatever the averaging (``averaging="mean"`` gives
    the paper's mean + DTW configuration);
    :class:`RBFWeightClassifier` compares RBF weights instead, and
    :class:`DTWNeighborsClassifier` the training demonstrations themselves.

    Parameters
    ----------%(averaging)s
    metric : {"dtw_per_axis", "dtw", "qdtw"}, default="dtw_per_axis"
        Distance between a query and a prototype: per-axis DTW of the
        positions (Eq. 3), dependent DTW over all channels, or QDTW
        (positions and geodesic orientation angle, poses only); see
        :mod:`skpih.metrics`. ``"dtw"`` on poses compares the quaternion
        components as plain channels; since a trajectory's quaternion sign
        is arbitrary, its distance is the smaller of the DTW of the query
        and of the query with negated quaternions (so it is sign
        invariant), and k-means (``n_prototypes_per_class > 1``) clusters
        under ``"qdtw"``. The nearest prototype is searched with lower
        bounds and early abandoning
        (:func:`skpih.metrics.nearest_prototypes`), exactly.%(metric_params)s%(resampling)s%(novelty)s%(novelty_score)s%(temperature)s%(data)s%(n_jobs)s%(execution)s

    Attributes
    ----------%(attributes)s
%(notes)s

    See Also
    --------
    RBFWeightClassifier : prototypes compared through their RBF weights.
    DTWNeighborsClassifier : k nearest training demonstrations under DTW.

    Examples
    --------
    >>> import numpy as np
    >>> from skpih.classification import DBAPrototypeClassifier
    >>> rng = np.random.default_rng(0)
    >>> t = np.linspace(0.0, 1.0, 40)
    >>> def curve(k): return np.column_stack(
    ...     [np.cos(k * t), np.sin(k * t), t]) + 0.01 * rng.standard_normal((40, 3))
    >>> X = [curve(1) for _ in range(3)] + [curve(3) for _ in range(3)]
    >>> y = ["a"] * 3 + ["b"] * 3
    >>> clf = DBAPrototypeClassifier(n_kernels=10, n_waypoints=30).fit(X, y)
    >>> clf.prototypes_.shape
    (2, 30, 3)
    >>> clf.predict([curve(1), curve(3)]).tolist()
    ['a', 'b']
    >>> clf.transform([curve(1)]).shape
    (1, 2)
    """)

    _parameter_constraints = {
        **_PrototypeClassifier._parameter_constraints,
        "metric": METRIC,
    }

    def __init__(
        self,
        *,
        averaging="dba",
        averaging_params=None,
        n_prototypes_per_class=1,
        max_prototypes_per_class=3,
        metric="dtw_per_axis",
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
        n_jobs=None,
        random_state=None,
        memory=None,
    ):
        self.averaging = averaging
        self.averaging_params = averaging_params
        self.n_prototypes_per_class = n_prototypes_per_class
        self.max_prototypes_per_class = max_prototypes_per_class
        self.metric = metric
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
        self.n_jobs = n_jobs
        self.random_state = random_state
        self.memory = memory

    @property
    def _prefix_metric(self):
        return self.metric

    def _pose_only(self):
        return [*super()._pose_only(),
                ("metric='qdtw'", self.metric == "qdtw")]

    def _comparison(self):
        params = self._metric_params()
        return DTWComparison(
            metric=self.metric, band=params["band"],
            orientation_weight=float(params["orientation_weight"]),
            n_kernels=self.n_kernels, n_waypoints=self.n_waypoints,
            parametrization=self._parametrization())
