"""``verbose``: a tqdm progress bar on stderr over the long steps of fit
(each class's prototypes, each leave-one-out average), nothing without it."""

import re

import numpy as np
import pytest
from joblib import Memory

from _data import CLASSIFIERS, FAST, make_set  # tests/ is on sys.path


def _bar_counts(err):
    """The ``n/total`` counters of the tqdm bars written to stderr."""
    return [tuple(map(int, m)) for m in re.findall(r"(\d+)/(\d+) \[", err)]


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
@pytest.mark.filterwarnings("ignore::skpih.exceptions.CalibrationWarning")
def test_verbose_zero_prints_nothing(Classifier, capsys):
    X, y = make_set(["line", "arc"], 3, seed=40)
    Classifier(novelty_threshold="auto", **FAST).fit(X, y)
    Classifier(**FAST).partial_fit(X, y)
    out, err = capsys.readouterr()
    assert out == "" and err == ""


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
@pytest.mark.filterwarnings("ignore::skpih.exceptions.CalibrationWarning")
def test_verbose_writes_a_bar_to_stderr(Classifier, capsys):
    X, y = make_set(["line", "arc", "lift"], 4, seed=41)
    # 3 classes of 4: per class the prototypes, 4 exact leave-one-out
    # averages (novelty_score="prototype", reused by temperature="auto")
    clf = Classifier(novelty_threshold="auto", novelty_score="prototype",
                     verbose=1, **FAST).fit(X, y)
    out, err = capsys.readouterr()
    assert out == ""
    assert Classifier.__name__ in err
    counts = _bar_counts(err)
    assert counts and counts[-1] == (15, 15)
    assert "class line" in err  # the last class fitted (classes_ order)
    # the default (neighbours' novelty off, temperature="auto"): one-step
    # leave-one-out averages
    Classifier(verbose=True, **FAST).fit(X, y)
    assert _bar_counts(capsys.readouterr()[1])[-1] == (15, 15)
    # without leave-one-out: one step per class
    Classifier(verbose=1, temperature=1.0, **FAST).fit(X, y)
    assert _bar_counts(capsys.readouterr()[1])[-1] == (3, 3)
    assert clf.score(X, y) == 1.0


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_verbose_bar_completes_from_a_cache(Classifier, capsys, tmp_path):
    X, y = make_set(["line", "arc"], 3, seed=42)
    memory = Memory(tmp_path, verbose=0)
    first = Classifier(verbose=1, memory=memory, **FAST).fit(X, y)
    again = Classifier(verbose=1, memory=memory, **FAST).fit(X, y)
    counts = _bar_counts(capsys.readouterr()[1])
    assert counts[-1] == (8, 8)  # 2 x (1 + 3), though nothing was computed
    np.testing.assert_array_equal(first.prototypes_, again.prototypes_)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_verbose_does_not_change_the_fit(Classifier, capsys):
    X, y = make_set(["line", "arc"], 4, seed=43)
    quiet = Classifier(n_prototypes_per_class=2, random_state=0, **FAST).fit(X, y)
    loud = Classifier(n_prototypes_per_class=2, random_state=0, verbose=2,
                      **FAST).fit(X, y)
    np.testing.assert_array_equal(quiet.prototypes_, loud.prototypes_)
    assert quiet.temperature_ == loud.temperature_
    # a change of verbose alone refits no class in partial_fit
    loud.set_params(verbose=0).partial_fit(X[:1], y[:1])
    assert loud._fitted_params == quiet.set_params(verbose=5)._params_snapshot()


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
@pytest.mark.parametrize("verbose", [-1, "yes", 1.5])
def test_bad_verbose_names_the_parameter(Classifier, verbose):
    X, y = make_set(["line", "arc"], 2, seed=44)
    with pytest.raises(ValueError, match="'verbose' parameter"):
        Classifier(verbose=verbose, **FAST).fit(X, y)
