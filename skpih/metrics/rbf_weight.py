"""The paper's RBF-weight similarity measure (Eq. 1 + Eq. 2).

Two trajectories encoded on the same kernels (:func:`skpih.rbf.rbf_encode`)
are compared weight by weight:

* Eq. 1, position: ``sqrt(sum_i ||p_a,i - p_c,i||^2)`` over the positional
  channels of the ``N`` weights;
* Eq. 2, orientation: ``sqrt(sum_i theta(q_a,i, q_c,i)^2)``, with ``theta``
  the geodesic angle of the weights' quaternions, each normalised first
  (the sign-invariant, numerically stable form of ``2 acos(Re(q_a conj(q_c)))``).

The distance of two poses is ``Eq. 1 + orientation_weight * Eq. 2``; of two
positions, Eq. 1 alone; of generic channels, the Euclidean (Frobenius)
distance of the weight matrices.
"""

import numpy as np

from .._core.rbf import weight_cdist
from .._utils.params import CHANNELS, NON_NEGATIVE_REAL, validate_params
from .._utils.validation import check_trajectories, check_trajectory

__all__ = ["rbf_weight_distance", "cdist_rbf_weight"]

_COMMON = {"orientation_weight": NON_NEGATIVE_REAL, **CHANNELS}


@validate_params(
    {"wa": "no_validation", "wb": "no_validation", **_COMMON},
    prefer_skip_nested_validation=True,
)
def rbf_weight_distance(
    wa, wb, orientation_weight=1.0, layout="auto", quaternion_order="wxyz"
):
    """RBF-weight distance of two encoded trajectories (paper Eq. 1 + Eq. 2).

    Parameters
    ----------
    wa, wb : array-like of shape (n_kernels, n_channels)
        RBF weights of two trajectories on the same kernels, e.g. from
        :func:`skpih.rbf.rbf_encode`.
    orientation_weight : float, default=1.0
        Factor of the orientation term (Eq. 2, radians) added to the
        position term (Eq. 1, units of the positions); the paper adds them
        with weight 1.
    layout : {"auto", "pose", "position", "generic"}, default="auto"
        Channel layout; ``"auto"`` reads 7 channels as a pose and 3 as a
        position by their count alone (quaternion weights are not unit);
        pass ``"generic"`` for weights of 7 generic channels.
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order of the quaternion weights of a pose.

    Returns
    -------
    distance : float
        ``Eq. 1 + orientation_weight * Eq. 2`` for poses, Eq. 1 for
        positions, the Euclidean distance of the weights otherwise. Invariant
        to the sign and the norm of each quaternion weight.

    Raises
    ------
    ValueError
        If the weights differ in shape, are not finite, or a quaternion
        weight has zero norm.

    Examples
    --------
    >>> import numpy as np
    >>> wa = np.tile([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0], (4, 1))
    >>> wb = wa.copy()
    >>> wb[:, 0] = 0.5                                  # shift x by 0.5
    >>> wb[:, 3:] = [np.cos(0.25), np.sin(0.25), 0, 0]  # turn 0.5 rad about x
    >>> round(rbf_weight_distance(wa, wb), 6)  # sqrt(4 * 0.25) + sqrt(4 * 0.25)
    2.0
    """
    a, layout_a = check_trajectory(
        wa, layout=layout, quaternion_order=quaternion_order, name="wa",
        weights=True,
    )
    b, _ = check_trajectory(
        wb, layout=layout, quaternion_order=quaternion_order, name="wb",
        weights=True,
    )
    if a.shape != b.shape or a.shape[0] != np.shape(wa)[0] or (
        b.shape[0] != np.shape(wb)[0]
    ):
        raise ValueError(
            f"wa and wb must be finite weights of the same shape (n_kernels, "
            f"n_channels), got shapes {np.shape(wa)} and {np.shape(wb)}."
        )
    return float(weight_cdist(a[None], b[None], orientation_weight,
                              layout_a)[0, 0])


def _check_weight_set(W, layout, quaternion_order, name):
    """Validated (n, N, d) array of internal weights and its layout."""
    weights, layout = check_trajectories(
        W, layout=layout, quaternion_order=quaternion_order, name=name,
        weights=True,
    )
    shapes = {w.shape for w in weights}
    if isinstance(W, np.ndarray):
        n_rows = {W.shape[1]}
    elif isinstance(W, (list, tuple)):
        n_rows = {np.shape(w)[0] for w in W}
    else:  # another iterable, already consumed: padding cannot be seen
        n_rows = {weights[0].shape[0]}
    if len(shapes) > 1 or n_rows != {weights[0].shape[0]}:
        raise ValueError(
            f"{name} must hold finite weights of one shape (n_kernels, "
            f"n_channels), without NaN padding; got shapes "
            f"{sorted(shapes)}."
        )
    return np.stack(weights), layout


@validate_params(
    {"WA": "no_validation", "WB": "no_validation", **_COMMON},
    prefer_skip_nested_validation=True,
)
def cdist_rbf_weight(
    WA, WB=None, orientation_weight=1.0, layout="auto", quaternion_order="wxyz"
):
    """Pairwise RBF-weight distances between two sets of encoded trajectories.

    Parameters
    ----------
    WA : array-like of shape (n_a, n_kernels, n_channels) or list of arrays
        RBF weights, one ``(n_kernels, n_channels)`` matrix per trajectory
        (e.g. the output of :class:`skpih.preprocessing.RBFWeightEncoder`).
    WB : array-like of shape (n_b, n_kernels, n_channels), default=None
        Second set; ``None`` compares ``WA`` with itself.
    orientation_weight : float, default=1.0
        Factor of the orientation term, see :func:`rbf_weight_distance`.
    layout : {"auto", "pose", "position", "generic"}, default="auto"
        Channel layout.
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order of the quaternion weights of poses.

    Returns
    -------
    distances : ndarray of shape (n_a, n_b)
        ``distances[i, j] = rbf_weight_distance(WA[i], WB[j])``; with
        ``WB=None``, a symmetric matrix with a zero diagonal.

    Examples
    --------
    >>> import numpy as np
    >>> W = np.array([np.zeros((4, 3)), np.ones((4, 3))])
    >>> cdist_rbf_weight(W)  # sqrt(4 * 3)
    array([[0.        , 3.46410162],
           [3.46410162, 0.        ]])
    """
    A, layout_a = _check_weight_set(WA, layout, quaternion_order, "WA")
    if WB is None:
        B = A
    else:
        B, _ = _check_weight_set(WB, layout, quaternion_order, "WB")
        if B.shape[1:] != A.shape[1:]:
            raise ValueError(
                f"WA and WB must hold weights of the same shape (n_kernels, "
                f"n_channels), got {A.shape[1:]} and {B.shape[1:]}."
            )
    return weight_cdist(A, B, orientation_weight, layout_a)
