"""The paper's experiment (section 3) as functions.

The protocol of Goerz et al.: for every error type, the correction
trajectories are split at random into ``train_size`` (7 in the paper)
demonstrations and the rest (3 in the paper). One prototype per error type is
averaged from its training demonstrations; every held-out correction
(3 x 12 = 36 in the paper) is classified correctly iff the prototype of its
own type is the most similar one. The experiment runs for every combination
of averaging (arithmetic mean after RBF resampling, DBA) and similarity
measure (RBF weights, Eq. 1 + 2; per-axis DTW, Eq. 3), plus two further
configurations of this package: QDTW as the similarity measure and two
prototypes per error type.

The paper reports one random split; here the split is repeated
``n_repeats`` times (seeded) and the accuracy is reported as mean and
standard deviation next to the paper's single-split values.

Novelty detection (the paper's discussion) is evaluated leave one error type
out: the classifiers are fitted on the training split of all the other types
with the conformal ``novelty_threshold="auto"``, once per novelty score
(:data:`NOVELTY_SCORES`); the held-out type's corrections (novel) and the
held-in test corrections (known) are scored with ``score_samples`` and
``novelty_pvalues``. The ROC AUC of the negated scores (novel = positive
class), the detection and false-alarm rates at the classifiers'
``novelty_alpha`` and the measured false-alarm rates at the nominal rates of
:data:`ALPHAS` are reported. To keep this affordable one split is used (the
first split of the classification experiment with the same seed); every
held-out type gets a real fit without it (see :func:`run_novelty`).

The experiments run as tasks on ``joblib.Parallel`` under the active
backend (``n_jobs`` worker processes by default; threads, or a dask cluster
under ``joblib.parallel_config(backend="dask")``): one task per repeat of
the classification experiment, one per configuration of the novelty
experiment. The fits of a task share a cache of barycenters (the
classifiers' ``memory`` parameter), so configurations that average alike
compute each barycenter once; the cache changes no result.

The method itself lives in :mod:`skpih.classification`; this package only
runs it, through the estimators' public API.
"""

from ._configurations import PAPER_ACCURACY, default_configurations
from ._novelty import (
    ALPHAS,
    NOVELTY_CONFIGURATIONS,
    NOVELTY_SCORES,
    run_novelty,
    summarize_novelty,
)
from ._protocol import (
    run_classification,
    stratified_splits,
    summarize_classification,
)
from ._report import OUTPUT_FILES, format_markdown, reproduce

__all__ = [
    "PAPER_ACCURACY",
    "default_configurations",
    "stratified_splits",
    "run_classification",
    "summarize_classification",
    "ALPHAS",
    "NOVELTY_CONFIGURATIONS",
    "NOVELTY_SCORES",
    "run_novelty",
    "summarize_novelty",
    "reproduce",
    "format_markdown",
    "OUTPUT_FILES",
]
