"""The nearest-prototype classifier under DTW (the paper's DTW method)."""

import numpy as np

from .._core.distances import cdist, metric_channels, nearest
from .._core.rbf import resample
from .._utils.params import BOOLEAN, METRIC
from ._base import _PrototypeClassifier
from ._docs import fill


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
    :class:`RBFWeightClassifier` compares RBF weights instead.

    Parameters
    ----------%(averaging_param)s
    metric : {"dtw_per_axis", "dtw", "qdtw"}, default="dtw_per_axis"
        Distance between a query and a prototype: per-axis DTW of the
        positions (Eq. 3), dependent DTW over all channels, or QDTW
        (positions and geodesic orientation angle, poses only); see
        :mod:`skpih.metrics`. ``"dtw"`` on poses compares the quaternion
        components as plain channels; since a trajectory's quaternion sign
        is arbitrary, its distance is the smaller of the DTW of the query
        and of the query with negated quaternions (so it is sign invariant;
        the nearest prototype is then found without pruning), and k-means
        (``n_prototypes_per_class > 1``) clusters under ``"qdtw"``.%(n_kernels)s
    n_waypoints : int or None, default=150
        Waypoints of each prototype (the paper: 150); ``None`` with
        ``n_kernels=None``: no resampling.
    parametrization : {"time", "arc_length"}, default="time"
        Path parameter of the RBF encoding (:func:`skpih.rbf.rbf_encode`).%(averaging)s
    resample_queries : bool, default=True
        Compare queries after the same RBF resampling to ``n_waypoints`` as
        the prototypes (so both are paths of equal length and sampling);
        ``False`` compares the raw queries (as does resampling off).
    orientation_weight : float >= 0, default=1.0
        Weight of the squared orientation angle in QDTW (metric and
        ``orientation="qdtw"``).
    prune : bool, default=True
        :meth:`predict` and :meth:`score_samples` search the nearest
        prototype with lower bounds and early abandoning
        (:func:`skpih.metrics.nearest_prototypes`), which skips most DTW
        computations when there are many prototypes; results are identical
        to the exhaustive search (which ``metric="dtw"`` on poses always
        uses).%(layout)s

    Attributes
    ----------%(attributes)s
%(notes)s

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
        "resample_queries": BOOLEAN,
        "prune": BOOLEAN,
    }

    def __init__(
        self,
        averaging="dba",
        metric="dtw_per_axis",
        n_kernels=25,
        n_waypoints=150,
        parametrization="time",
        window=None,
        max_iter=30,
        tol=1e-5,
        orientation="markley",
        n_prototypes_per_class=1,
        novelty_threshold=None,
        novelty_quantile="deprecated",
        novelty_margin="deprecated",
        novelty_label=None,
        temperature="auto",
        resample_queries=True,
        orientation_weight=1.0,
        prune=True,
        layout="auto",
        quaternion_order="wxyz",
        n_jobs=None,
        random_state=None,
        memory=None,
        *,
        novelty_score="neighbors",
        novelty_alpha=0.05,
        max_prototypes_per_class=3,
        sampling_rate=100.0,
        verbose=0,
    ):
        self.averaging = averaging
        self.metric = metric
        self.n_kernels = n_kernels
        self.n_waypoints = n_waypoints
        self.parametrization = parametrization
        self.window = window
        self.max_iter = max_iter
        self.tol = tol
        self.orientation = orientation
        self.n_prototypes_per_class = n_prototypes_per_class
        self.novelty_threshold = novelty_threshold
        self.novelty_score = novelty_score
        self.novelty_alpha = novelty_alpha
        self.max_prototypes_per_class = max_prototypes_per_class
        self.sampling_rate = sampling_rate
        self.novelty_quantile = novelty_quantile
        self.novelty_margin = novelty_margin
        self.novelty_label = novelty_label
        self.temperature = temperature
        self.resample_queries = resample_queries
        self.orientation_weight = orientation_weight
        self.prune = prune
        self.layout = layout
        self.quaternion_order = quaternion_order
        self.n_jobs = n_jobs
        self.random_state = random_state
        self.memory = memory
        self.verbose = verbose

    def _pose_only_params(self):
        return [("orientation", "qdtw"), ("metric", "qdtw")]

    def _prefix_metric(self):
        return self.metric

    def _clustering_metric(self, layout):
        return "qdtw" if self._sign_ambiguous(layout) else self.metric

    def _sign_ambiguous(self, layout):
        """Raw DTW over quaternion channels depends on their global sign."""
        return self.metric == "dtw" and layout == "pose"

    def _embed_queries(self, trajectories, layout):
        if not self.resample_queries or self.n_kernels is None:
            return list(trajectories)
        return [
            resample(t, self.n_kernels, self.n_waypoints, self.parametrization, layout)
            for t in trajectories
        ]

    def _embed_prototypes(self, prototypes, layout):
        return list(prototypes)

    def _pairwise(self, Q, P, layout):
        distances = cdist(Q, P, self.metric, layout, self.window,
                          self.orientation_weight, self.n_jobs)
        if self._sign_ambiguous(layout):
            flipped = [np.hstack([q[:, :3], -q[:, 3:]]) for q in Q]
            distances = np.minimum(
                distances, cdist(flipped, P, self.metric, layout, self.window,
                                 self.orientation_weight, self.n_jobs)
            )
        return distances

    def _within(self, Q, layout):
        if self._sign_ambiguous(layout):
            return super()._within(Q, layout)
        # each pair once (the kernels' cost is symmetric bit for bit), and
        # through the store of pairs of the experiments where one is active
        return cdist(Q, None, self.metric, layout, self.window,
                     self.orientation_weight, self.n_jobs)

    def _nearest(self, Q, P, layout):
        if self._sign_ambiguous(layout):
            return super()._nearest(Q, P, layout)
        indices, costs, _ = nearest(
            metric_channels(Q, self.metric, layout),
            metric_channels(P, self.metric, layout), self.metric, self.window,
            self.prune, self.n_jobs, self.orientation_weight,
        )
        return indices, np.sqrt(costs)
