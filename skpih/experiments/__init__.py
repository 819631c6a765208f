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

The fits of a run share a cache of DBA barycenters and class prototypes
(the classifiers' ``memory`` parameter; kept by each worker process across
the tasks it runs, and shared between the workers through a temporary
directory): configurations that differ only in the similarity measure, the
novelty experiment's fits and k-means clusters that recur across splits
average each set of demonstrations once per run. The
workers are processes (joblib's default backend; ``n_jobs``); the ``skpih
reproduce`` command forks them from a fork server that has imported skpih
once, so they start at once. The cache changes no result.

The method itself lives in :mod:`skpih.classification`; this package only
runs it, through the estimators' public API.
"""

from .._lazy import lazy_attributes

# imported on first use: the skpih command imports the worker module before
# scikit-learn, to start its fork server first
_NAMES = {
    "PAPER_ACCURACY": "_configurations",
    "default_configurations": "_configurations",
    "ALPHAS": "_novelty",
    "NOVELTY_SCORES": "_novelty",
    "run_novelty": "_novelty",
    "summarize_novelty": "_novelty",
    "run_classification": "_protocol",
    "stratified_splits": "_protocol",
    "summarize_classification": "_protocol",
    "OUTPUT_FILES": "_report",
    "format_markdown": "_report",
    "reproduce": "_report",
}

__all__ = [
    "PAPER_ACCURACY",
    "default_configurations",
    "stratified_splits",
    "run_classification",
    "summarize_classification",
    "ALPHAS",
    "NOVELTY_SCORES",
    "run_novelty",
    "summarize_novelty",
    "reproduce",
    "format_markdown",
    "OUTPUT_FILES",
]

__getattr__, __dir__ = lazy_attributes(__name__, _NAMES)
