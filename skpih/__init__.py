"""skpih: learning robot exception strategies from demonstrated trajectories.

The public names most users need are importable from the top level:

* classifiers: :class:`DBAPrototypeClassifier`, :class:`RBFWeightClassifier`,
  :class:`DTWNeighborsClassifier`;
* transformers: :class:`RBFResampler`, :class:`RBFWeightEncoder`,
  :class:`QuaternionHemisphere`;
* averaging and clustering: :func:`mean_trajectory`, :func:`dba`,
  :func:`dtw_kmeans`, :class:`DTWKMeans`.

The distances are in :mod:`skpih.metrics`, quaternion tools in
:mod:`skpih.quaternion`, the RBF path encoding in :mod:`skpih.rbf`, data sets
in :mod:`skpih.datasets`, the generation of corrections for new error
poses in :mod:`skpih.generation` and the paper's experiment in
:mod:`skpih.experiments`. Importing skpih compiles nothing: the numba
kernels compile (or load from their on-disk cache) on first call.
"""

__version__ = "0.1.0"

from . import (
    barycenters,
    classification,
    clustering,
    datasets,
    exceptions,
    experiments,
    generation,
    metrics,
    model_selection,
    preprocessing,
    quaternion,
    rbf,
)
from .barycenters import dba, mean_trajectory
from .classification import (
    DBAPrototypeClassifier,
    DTWNeighborsClassifier,
    RBFWeightClassifier,
)
from .clustering import DTWKMeans, dtw_kmeans
from .preprocessing import QuaternionHemisphere, RBFResampler, RBFWeightEncoder

__all__ = [
    "barycenters",
    "classification",
    "clustering",
    "datasets",
    "exceptions",
    "experiments",
    "generation",
    "metrics",
    "model_selection",
    "preprocessing",
    "quaternion",
    "rbf",
    "DBAPrototypeClassifier",
    "DTWKMeans",
    "DTWNeighborsClassifier",
    "QuaternionHemisphere",
    "RBFResampler",
    "RBFWeightClassifier",
    "RBFWeightEncoder",
    "__version__",
    "dba",
    "dtw_kmeans",
    "mean_trajectory",
]
