"""``temperature="auto"``: temperature scaling of the class probabilities
(private).

:meth:`predict_proba` is ``softmax(-d_c / T)`` over the distances ``d_c`` of
a query to each class's nearest prototype. ``"auto"`` fits ``T`` by
maximising the log-likelihood of the training labels under these
probabilities (temperature scaling, Guo et al. 2017), with each training
demonstration's own-class distance taken to prototypes averaged without it
(leave-one-out): the in-sample distance is biased low and would give an
over-confident ``T``.
"""

import numpy as np
from scipy.optimize import minimize_scalar
from scipy.special import logsumexp

#: ``T`` is searched in ``[scale / TEMPERATURE_RANGE, scale *
#: TEMPERATURE_RANGE]``, ``scale`` the median of the positive distances:
#: with perfectly separated leave-one-out distances the likelihood grows as
#: ``T`` falls, and the lower end bounds how sharp the probabilities get.
TEMPERATURE_RANGE = 100.0

#: ``"auto"`` fits ``T`` from at most this many training demonstrations
#: (their distances to every prototype cost as many DTW computations as a
#: prediction of them): one number is well determined by a thousand
#: likelihood terms, and the cost then grows with the number of prototypes
#: only.
MAX_SAMPLES = 1000


def sample_indices(sizes, max_samples=None):
    """Indices of the demonstrations of each class that the fit uses.

    All of them when the classes hold at most ``max_samples`` in total;
    otherwise ``ceil(n_c * max_samples / n)`` of a class of ``n_c``
    (at least one, at most ``n_c``), evenly spaced over its demonstrations.

    Parameters
    ----------
    sizes : sequence of int
        Number of demonstrations of each class.
    max_samples : int, default=None
        None: :data:`MAX_SAMPLES`.

    Returns
    -------
    indices : list of ndarray of int

    Examples
    --------
    >>> [i.tolist() for i in sample_indices([3, 2], max_samples=10)]
    [[0, 1, 2], [0, 1]]
    >>> [i.tolist() for i in sample_indices([10, 4], max_samples=7)]
    [[0, 2, 4, 7, 9], [0, 3]]
    """
    if max_samples is None:
        max_samples = MAX_SAMPLES
    total = int(sum(sizes))
    if total <= max_samples:
        return [np.arange(n) for n in sizes]
    out = []
    for n in sizes:
        m = min(n, max(1, -(-n * max_samples // total)))
        out.append(np.unique(np.round(np.linspace(0, n - 1, m)).astype(int)))
    return out


def negative_log_likelihood(log_temperature, distances, labels):
    """Mean negative log-likelihood of ``labels`` under
    ``softmax(-distances / exp(log_temperature))``.

    Parameters
    ----------
    log_temperature : float
    distances : ndarray of shape (n, n_classes)
        Distance of each sample to each class.
    labels : ndarray of shape (n,)
        Index of each sample's class.

    Returns
    -------
    nll : float
    """
    scaled = -distances / np.exp(log_temperature)
    own = scaled[np.arange(labels.size), labels]
    return float(np.mean(logsumexp(scaled, axis=1) - own))


def fit_temperature(distances, labels):
    """The temperature maximising the likelihood of ``labels``, or None.

    The negative log-likelihood is convex in ``1 / T`` (a log-sum-exp of
    linear functions plus a linear term), so unimodal in ``log T``, and a
    bounded Brent search on ``log T`` finds its minimum in the searched
    range (see :data:`TEMPERATURE_RANGE`).

    Parameters
    ----------
    distances : ndarray of shape (n, n_classes)
        Each training demonstration's distance to each class (its own as
        leave-one-out; ``inf`` where it has none).
    labels : ndarray of shape (n,)
        Index of each demonstration's class.

    Returns
    -------
    temperature : float or None
        None when the labels carry no information about ``T``: fewer than
        two classes, no demonstration with a finite own-class distance, or
        no positive distance (every probability is then uniform).
    """
    if distances.ndim != 2 or distances.shape[1] < 2:
        return None
    keep = np.isfinite(distances[np.arange(labels.size), labels])
    distances, labels = distances[keep], labels[keep]
    finite = distances[np.isfinite(distances)]
    positive = finite[finite > 0]
    if labels.size == 0 or positive.size == 0:
        return None
    scale = float(np.median(positive))
    bounds = (np.log(scale / TEMPERATURE_RANGE), np.log(scale * TEMPERATURE_RANGE))
    result = minimize_scalar(negative_log_likelihood, bounds=bounds,
                             args=(distances, labels), method="bounded",
                             options={"xatol": 1e-6})
    return float(np.exp(result.x))
