"""skpih: learning robot exception strategies from demonstrated trajectories.

The public names most users need are importable from the top level:

* classifiers: :class:`DBAPrototypeClassifier`, :class:`RBFWeightClassifier`;
* transformers: :class:`RBFResampler`, :class:`RBFWeightEncoder`,
  :class:`QuaternionHemisphere`;
* averaging and clustering: :func:`mean_trajectory`, :func:`dba`,
  :func:`dtw_kmeans`, :class:`DTWKMeans`.

The distances are in :mod:`skpih.metrics`, quaternion tools in
:mod:`skpih.quaternion`, the RBF path encoding in :mod:`skpih.rbf`, data sets
in :mod:`skpih.datasets` and the paper's experiment in
:mod:`skpih.experiments`. Importing skpih compiles nothing and imports
nothing else: each name (and module) is imported on first use, and numba
kernels compile (or load from their cache) on first call.
"""

__version__ = "0.1.0"

from ._lazy import lazy_attributes

#: The top-level names and the modules that define them, imported on first
#: use (PEP 562): ``import skpih`` stays light (the ``skpih`` command
#: starts its worker processes before it imports scikit-learn).
_NAMES = {
    "dba": "barycenters",
    "mean_trajectory": "barycenters",
    "DBAPrototypeClassifier": "classification",
    "RBFWeightClassifier": "classification",
    "DTWKMeans": "clustering",
    "dtw_kmeans": "clustering",
    "QuaternionHemisphere": "preprocessing",
    "RBFResampler": "preprocessing",
    "RBFWeightEncoder": "preprocessing",
}

#: The public modules, also reachable as attributes of the package.
_MODULES = (
    "barycenters", "classification", "cli", "clustering", "datasets",
    "exceptions", "experiments", "metrics", "model_selection", "plotting",
    "preprocessing", "quaternion", "rbf",
)

__all__ = [
    "DBAPrototypeClassifier",
    "DTWKMeans",
    "QuaternionHemisphere",
    "RBFResampler",
    "RBFWeightClassifier",
    "RBFWeightEncoder",
    "__version__",
    "dba",
    "dtw_kmeans",
    "mean_trajectory",
]


__getattr__, __dir__ = lazy_attributes(__name__, _NAMES, _MODULES)
