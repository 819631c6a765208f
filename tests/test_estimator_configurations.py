"""scikit-learn's estimator checks on every configuration of the classifiers.

Every averaging, every metric that takes the checks' data and every kind of
``n_prototypes_per_class``. The checks draw 2-D arrays, which skpih reads as
sets of univariate series: ``metric="qdtw"`` needs poses and is left out
(its refusal of other data is tested with the pose-only options).
"""

import inspect

import pytest
from sklearn.utils.estimator_checks import parametrize_with_checks

from skpih import DBAPrototypeClassifier, RBFWeightClassifier

FAST = dict(n_kernels=8, n_waypoints=30, averaging_params={"max_iter": 5})

CONFIGURATIONS = [
    DBAPrototypeClassifier(averaging=averaging, metric=metric,
                           n_prototypes_per_class=k, **FAST)
    for averaging in ("dba", "mean")
    for metric in ("dtw_per_axis", "dtw")
    for k in (1, 2, "auto")
] + [
    RBFWeightClassifier(averaging=averaging, n_prototypes_per_class=k, **FAST)
    for averaging in ("dba", "mean")
    for k in (1, 2, "auto")
]


@parametrize_with_checks(CONFIGURATIONS)
# scikit-learn's check of a NaN target casts it to an integer first
@pytest.mark.filterwarnings(
    "ignore:invalid value encountered in cast:RuntimeWarning")
def test_every_configuration_passes_the_estimator_checks(estimator, check):
    check(estimator)


def _parameters(cls):
    return list(inspect.signature(cls.__init__).parameters.values())[1:]


@pytest.mark.parametrize("cls, most", [(DBAPrototypeClassifier, 18),
                                       (RBFWeightClassifier, 16)])
def test_classifier_parameters_are_few_and_keyword_only(cls, most):
    parameters = _parameters(cls)
    assert len(parameters) <= most
    assert all(p.kind is inspect.Parameter.KEYWORD_ONLY for p in parameters)
    with pytest.raises(TypeError):
        cls("dba")


def test_both_classifiers_share_one_order_of_parameters():
    dba = [p.name for p in _parameters(DBAPrototypeClassifier)]
    rbf = [p.name for p in _parameters(RBFWeightClassifier)]
    assert [name for name in dba if name in rbf] == rbf
