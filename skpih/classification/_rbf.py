"""The nearest-prototype classifier on RBF weights (the paper's Eq. 1 + 2)."""

import numpy as np

from .._core.rbf import encode
from .._utils.validation import to_user_order
from ..metrics.rbf_weight import cdist_rbf_weight
from ._base import _PrototypeClassifier
from ._docs import fill


class RBFWeightClassifier(_PrototypeClassifier):
    __doc__ = fill("""Nearest-prototype classifier on RBF weights (paper Eq. 1 + 2).

    Prototypes are computed as in :class:`DBAPrototypeClassifier`; each
    prototype and each query is then encoded as ``n_kernels`` RBF weights
    (:func:`skpih.rbf.rbf_encode`) and compared with
    ``SM_RBF,p + orientation_weight * SM_RBF,o`` (paper Eq. 1 + Eq. 2,
    :func:`skpih.metrics.rbf_weight.cdist_rbf_weight`); position-only data
    use Eq. 1 alone, generic channels the Euclidean distance of the weights.

    Parameters
    ----------%(averaging_param)s%(n_kernels_rbf)s
    n_waypoints : int, default=150
        Waypoints of each prototype (the paper: 150); ``None`` is refused
        (see ``n_kernels``).
    parametrization : {"time", "arc_length"}, default="time"
        Path parameter of the RBF encoding (:func:`skpih.rbf.rbf_encode`).
    orientation_weight : float >= 0, default=1.0
        Weight of the orientation term Eq. 2 (and of the orientation in
        QDTW when ``orientation="qdtw"``).%(averaging)s%(layout)s

    Attributes
    ----------%(attributes)s
    prototype_weights_ : ndarray of shape (n_prototypes, n_kernels, n_channels)
        RBF weights of the prototypes (poses in ``quaternion_order``).
%(notes)s
    Multi-modal classes are clustered under per-axis DTW.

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
        averaging="dba",
        n_kernels=25,
        n_waypoints=150,
        parametrization="time",
        orientation_weight=1.0,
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
        self.n_kernels = n_kernels
        self.n_waypoints = n_waypoints
        self.parametrization = parametrization
        self.orientation_weight = orientation_weight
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
        self.layout = layout
        self.quaternion_order = quaternion_order
        self.n_jobs = n_jobs
        self.random_state = random_state
        self.memory = memory
        self.verbose = verbose

    def _check_params(self):
        if self.n_kernels is None or self.n_waypoints is None:
            raise ValueError(
                "RBFWeightClassifier compares the weights of n_kernels RBF "
                "kernels and averages prototypes of n_waypoints waypoints, so "
                "it cannot turn resampling off: n_kernels and n_waypoints "
                f"must be integers, got n_kernels={self.n_kernels!r} and "
                f"n_waypoints={self.n_waypoints!r}. To compare trajectories "
                "as given, use DBAPrototypeClassifier(n_kernels=None, "
                "n_waypoints=None)."
            )
        super()._check_params()

    def _embed_queries(self, trajectories, layout):
        return np.stack([
            encode(t, self.n_kernels, self.parametrization, layout)
            for t in trajectories
        ])

    _embed_prototypes = _embed_queries

    def _pairwise(self, Q, P, layout):
        return cdist_rbf_weight(
            Q, P, orientation_weight=self.orientation_weight, layout=layout,
            quaternion_order="wxyz",
        )

    def _assemble(self):
        super()._assemble()
        self.prototype_weights_ = (
            to_user_order(self._embedded, self.quaternion_order)
            if self.layout_ == "pose" else self._embedded.copy()
        )
