"""Tests of skpih.experiments: the paper's protocol, not its scores."""

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from sklearn.base import BaseEstimator, ClassifierMixin, clone

from _data import read_csv_exact  # tests/ is on sys.path

from skpih.datasets import make_peg_in_hole
from skpih.experiments import (
    PAPER_ACCURACY,
    default_configurations,
    format_markdown,
    reproduce,
    run_classification,
    run_novelty,
    stratified_splits,
    summarize_classification,
    summarize_novelty,
)

LABELS = ["x-10_y+10_rx0_ry0_rz0", "x-10_y0_rx0_ry+10_rz0",
          "x+10_y0_rx0_ry0_rz0", "x0_y+10_rx+10_ry0_rz0"]
SMALL = {"n_waypoints": 30, "n_kernels": 8, "averaging_params": {"max_iter": 5}}
TRAIN_SIZE = 3

# three training corrections of each type calibrate novelty on few
# leave-one-out scores: the classifiers say so
pytestmark = pytest.mark.filterwarnings(
    "ignore::skpih.exceptions.CalibrationWarning")


@pytest.fixture(scope="module")
def data():
    return make_peg_in_hole(n_corrections=5, error_types=LABELS,
                            random_state=0)


@pytest.fixture(scope="module")
def configurations():
    return default_configurations(**SMALL)


@pytest.fixture(scope="module")
def classification(data, configurations):
    return run_classification(data, n_repeats=3, train_size=TRAIN_SIZE,
                              configurations=configurations, random_state=1,
                              return_splits=True)


@pytest.fixture(scope="module")
def novelty(data, configurations):
    subset = {k: configurations[k] for k in ("dba-dtw", "mean-rbf")}
    return run_novelty(data, train_size=TRAIN_SIZE, configurations=subset,
                       random_state=1)


# --------------------------------------------------------------- splits
@settings(max_examples=40, deadline=None)
@given(counts=st.lists(st.integers(2, 12), min_size=1, max_size=6),
       train_size=st.integers(1, 11), n_repeats=st.integers(1, 4),
       seed=st.integers(0, 2 ** 31 - 1))
def test_splits_are_stratified_partitions(counts, train_size, n_repeats,
                                          seed):
    y = np.repeat(np.arange(len(counts)), counts)
    if min(counts) <= train_size:
        with pytest.raises(ValueError, match="train_size"):
            stratified_splits(y, n_repeats, train_size, seed)
        return
    splits = stratified_splits(y, n_repeats, train_size, seed)
    assert len(splits) == n_repeats
    for train, test in splits:
        assert np.intersect1d(train, test).size == 0
        np.testing.assert_array_equal(np.sort(np.r_[train, test]),
                                      np.arange(len(y)))
        np.testing.assert_array_equal(np.bincount(y[train]),
                                      np.full(len(counts), train_size))
        np.testing.assert_array_equal(np.bincount(y[test]),
                                      np.asarray(counts) - train_size)


def test_paper_split_is_7_3_per_type():
    y = np.repeat(np.arange(12), 10)
    for train, test in stratified_splits(y, n_repeats=5, random_state=0):
        assert len(test) == 36
        assert set(np.bincount(y[train])) == {7}
        assert set(np.bincount(y[test])) == {3}


def test_splits_vary_between_repeats_and_seeds():
    y = np.repeat(np.arange(12), 10)
    first = stratified_splits(y, n_repeats=2, random_state=0)
    assert not np.array_equal(first[0][1], first[1][1])
    again = stratified_splits(y, n_repeats=2, random_state=0)
    other = stratified_splits(y, n_repeats=2, random_state=1)
    for (a, b), (c, d) in zip(first, again):
        np.testing.assert_array_equal(a, c)
        np.testing.assert_array_equal(b, d)
    assert not np.array_equal(first[0][1], other[0][1])


def test_returned_splits_are_stratified(data, classification):
    frame, splits = classification
    y = np.asarray(data.target)
    assert len(splits) == 3
    for train, test in splits:
        _, train_counts = np.unique(y[train], return_counts=True)
        _, test_counts = np.unique(y[test], return_counts=True)
        assert set(train_counts) == {TRAIN_SIZE}
        assert set(test_counts) == {5 - TRAIN_SIZE}
    assert set(frame["n_test"]) == {len(LABELS) * (5 - TRAIN_SIZE)}
    assert set(frame["n_train"]) == {len(LABELS) * TRAIN_SIZE}


# ------------------------------------------------------- classification
def test_every_configuration_and_repeat_is_present(classification,
                                                   configurations):
    frame, _ = classification
    assert list(configurations) == [
        "mean-rbf", "dba-rbf", "mean-dtw", "dba-dtw", "dba-qdtw",
        "dba-dtw-k2", "dba-dtw-auto", "nn-dtw"]
    pairs = set(zip(frame["configuration"], frame["repeat"]))
    assert pairs == {(c, r) for c in configurations for r in range(3)}
    assert len(frame) == len(pairs)
    described = frame.drop_duplicates("configuration").set_index(
        "configuration")
    assert described.loc["dba-rbf", "similarity"] == "rbf"
    assert described.loc["mean-dtw", "similarity"] == "dtw_per_axis"
    assert described.loc["mean-dtw", "averaging"] == "mean"
    assert described.loc["dba-qdtw", "similarity"] == "qdtw"
    assert described.loc["dba-dtw-k2", "n_prototypes_per_class"] == 2
    assert described.loc["dba-dtw", "n_prototypes_per_class"] == 1
    # the nearest training correction: no averaging, one neighbour
    assert described.loc["nn-dtw", "averaging"] == "none"
    assert described.loc["nn-dtw", "similarity"] == "dtw_per_axis"
    assert described.loc["nn-dtw", "n_prototypes_per_class"] == "1-NN"


def test_parameters_go_to_the_classifiers_that_have_them(configurations):
    from skpih.classification import DTWNeighborsClassifier

    for name, estimator in configurations.items():
        params = estimator.get_params()
        assert params["n_waypoints"] == 30 and params["n_kernels"] == 8, name
        if isinstance(estimator, DTWNeighborsClassifier):
            assert "averaging_params" not in params
            assert params["n_neighbors"] == 1
            assert params["metric"] == "dtw_per_axis"
        else:
            assert params["averaging_params"] == {"max_iter": 5}, name
            assert params["temperature"] == "median", name


@pytest.mark.parametrize("name", ["nn-dtw"])
def test_accuracy_is_nearest_training_correction_of_own_type(
        data, classification, configurations, name):
    # the neighbours configuration: correct iff the nearest training
    # correction (per-axis DTW of the resampled corrections) is of the type
    from skpih.metrics import cdist_dtw
    from skpih.preprocessing import RBFResampler

    frame, splits = classification
    X, y = data.data, np.asarray(data.target)
    train, test = splits[1]
    resample = RBFResampler(n_kernels=8, n_waypoints=30)
    distances = cdist_dtw(resample.fit_transform([X[i] for i in test])[:, :, :3],
                          resample.transform([X[i] for i in train])[:, :, :3],
                          metric="dtw_per_axis", layout="position")
    nearest = y[train][np.argmin(distances, axis=1)]
    row = frame[(frame["configuration"] == name) & (frame["repeat"] == 1)]
    assert int(row["n_correct"].iloc[0]) == int(np.sum(nearest == y[test]))


def test_accuracies_are_fractions_of_the_test_set(classification):
    frame, _ = classification
    assert frame["accuracy"].between(0, 1).all()
    assert (frame["n_correct"] <= frame["n_test"]).all()
    np.testing.assert_array_equal(frame["accuracy"],
                                  frame["n_correct"] / frame["n_test"])


@pytest.mark.parametrize("name", ["dba-rbf", "mean-dtw"])
def test_accuracy_is_nearest_prototype_of_own_type(data, classification,
                                                   configurations, name):
    # Recompute one row from the classifier's distances to the prototypes:
    # a test correction is correct iff the nearest prototype is its type's.
    frame, splits = classification
    X, y = data.data, np.asarray(data.target)
    train, test = splits[1]
    clf = clone(configurations[name]).fit([X[i] for i in train], y[train])
    distances = clf.transform([X[i] for i in test])
    nearest = clf.prototype_labels_[np.argmin(distances, axis=1)]
    row = frame[(frame["configuration"] == name) & (frame["repeat"] == 1)]
    assert int(row["n_correct"].iloc[0]) == int(np.sum(nearest == y[test]))


def test_same_seed_same_results_other_seed_other_splits(data,
                                                        configurations,
                                                        classification):
    subset = {"mean-dtw": configurations["mean-dtw"]}
    frame, splits = classification
    again, again_splits = run_classification(
        data, n_repeats=3, train_size=TRAIN_SIZE, configurations=subset,
        random_state=1, return_splits=True)
    expected = frame[frame["configuration"] == "mean-dtw"].reset_index(
        drop=True)
    # the full frame's n_prototypes_per_class holds "auto" too (object dtype)
    pd.testing.assert_frame_equal(again, expected, check_dtype=False)
    for (a, b), (c, d) in zip(splits, again_splits):
        np.testing.assert_array_equal(a, c)
        np.testing.assert_array_equal(b, d)
    _, other = run_classification(data, n_repeats=1, train_size=TRAIN_SIZE,
                                  configurations=subset, random_state=2,
                                  return_splits=True)
    assert not np.array_equal(other[0][1], splits[0][1])


class _SeedRecorder(ClassifierMixin, BaseEstimator):
    """Predicts its training set's first label; records its random_state."""

    seen = []

    def __init__(self, random_state=None):
        self.random_state = random_state

    def fit(self, X, y):
        self.classes_ = np.unique(y)
        type(self).seen.append(self.random_state)
        return self

    def predict(self, X):
        return np.full(len(X), self.classes_[0])


def _recorded_seeds(data, **kwargs):
    _SeedRecorder.seen = []
    run_classification(data, train_size=TRAIN_SIZE,
                       configurations={"recorder": _SeedRecorder()}, **kwargs)
    return list(_SeedRecorder.seen)


def _spawned_seeds(entropy, n_repeats):
    # numpy's own spawning, independent of the code under test
    children = np.random.SeedSequence(entropy).spawn(n_repeats)
    return [int(child.generate_state(1, dtype=np.uint32)[0])
            for child in children]


def test_every_repeat_gets_its_own_seed_independent_of_n_repeats(data):
    seeds = _recorded_seeds(data, n_repeats=4, random_state=5)
    assert seeds == _spawned_seeds(5, 4)
    assert len(set(seeds)) == 4
    # fewer or more repeats: the shared repeats keep their seeds
    assert _recorded_seeds(data, n_repeats=2, random_state=5) == seeds[:2]
    assert _recorded_seeds(data, n_repeats=6, random_state=5)[:4] == seeds
    assert _recorded_seeds(data, n_repeats=4, random_state=6) != seeds


def test_a_random_state_instance_seeds_from_a_copy_of_itself(data):
    rng = np.random.RandomState(3)
    seeds = _recorded_seeds(data, n_repeats=3, random_state=rng)
    entropy = np.random.RandomState(3).randint(np.iinfo(np.int32).max)
    assert seeds == _spawned_seeds(entropy, 3)
    # the instance advanced by the splits only
    reference = np.random.RandomState(3)
    stratified_splits(data.target, 3, TRAIN_SIZE, reference)
    assert rng.randint(2 ** 31) == reference.randint(2 ** 31)


def test_splits_of_fewer_repeats_are_a_prefix(data):
    _, five = run_classification(data, n_repeats=5, train_size=TRAIN_SIZE,
                                 configurations={"r": _SeedRecorder()},
                                 random_state=2, return_splits=True)
    _, two = run_classification(data, n_repeats=2, train_size=TRAIN_SIZE,
                                configurations={"r": _SeedRecorder()},
                                random_state=2, return_splits=True)
    for (a, b), (c, d) in zip(two, five):
        np.testing.assert_array_equal(a, c)
        np.testing.assert_array_equal(b, d)


def test_parallel_equals_sequential(data, configurations, classification):
    subset = {"dba-dtw-k2": configurations["dba-dtw-k2"]}
    frame, _ = classification
    parallel = run_classification(data, n_repeats=3, train_size=TRAIN_SIZE,
                                  configurations=subset, random_state=1,
                                  n_jobs=2)
    expected = frame[frame["configuration"] == "dba-dtw-k2"].reset_index(
        drop=True)
    pd.testing.assert_frame_equal(parallel, expected, check_dtype=False)


def test_a_process_backend_gives_the_same_results(data, configurations,
                                                 classification):
    """Under joblib's process backend (the experiments' default) each worker
    has its own barycenter cache: results do not change."""
    import joblib

    subset = {name: configurations[name] for name in ("dba-rbf", "dba-dtw")}
    frame, _ = classification
    with joblib.parallel_backend("loky", n_jobs=2):
        parallel = run_classification(data, n_repeats=3,
                                      train_size=TRAIN_SIZE,
                                      configurations=subset, random_state=1,
                                      n_jobs=2)
    expected = frame[frame["configuration"].isin(list(subset))].reset_index(
        drop=True)
    pd.testing.assert_frame_equal(parallel, expected, check_dtype=False)


def test_configuration_names_select_defaults(data):
    frame = run_classification(
        (data.data, data.target), n_repeats=1, train_size=TRAIN_SIZE,
        configurations={"mine": default_configurations(**SMALL)["dba-dtw"]})
    assert frame["configuration"].tolist() == ["mine"]
    with pytest.raises(ValueError, match="unknown names.*'nope'"):
        run_classification(data, configurations=["dba-dtw", "nope"])


def test_summary_matches_per_repeat_rows(classification):
    frame, _ = classification
    summary = summarize_classification(frame).set_index("configuration")
    assert list(summary.index) == list(dict.fromkeys(frame["configuration"]))
    for name, group in frame.groupby("configuration"):
        acc = group["accuracy"].to_numpy()
        row = summary.loc[name]
        assert row["n_repeats"] == len(acc)
        np.testing.assert_allclose(row["accuracy_mean"], np.mean(acc))
        np.testing.assert_allclose(row["accuracy_std"], np.std(acc, ddof=1))
        assert row["accuracy_min"] == acc.min()
        assert row["accuracy_max"] == acc.max()
    np.testing.assert_array_equal(
        summary.loc[list(PAPER_ACCURACY), "paper_accuracy"],
        [27 / 36, 26 / 36, 35 / 36, 1.0])
    assert summary.loc[["dba-qdtw", "dba-dtw-k2"],
                       "paper_accuracy"].isna().all()


# -------------------------------------------------------------- novelty
def test_novelty_rows_and_ranges(data, novelty):
    y = np.asarray(data.target)
    assert set(zip(novelty["configuration"], novelty["novelty_score"],
                   novelty["held_out"])) == {
        (c, score, label) for c in ("dba-dtw", "mean-rbf")
        for score in ("neighbors", "prototype") for label in LABELS}
    assert len(novelty) == 2 * 2 * len(LABELS)
    # 9 calibration scores (3 known types of 3): the smallest achievable
    # rate 1/(9 + 1) replaces 0.05 (with a CalibrationWarning)
    assert (novelty["alpha"] == 1 / (3 * TRAIN_SIZE + 1)).all()
    rates = [c for c in novelty if c.startswith(("false_alarm_at_",
                                                 "detection_at_"))]
    assert sorted(rates) == sorted(
        f"{kind}_at_{a:g}" for kind in ("false_alarm", "detection")
        for a in (0.01, 0.05, 0.1, 0.2))
    # the classifiers' own rate (0.1) and the column at 0.1 agree; no
    # p-value is below 1/(n + 1) = 0.1
    np.testing.assert_array_equal(novelty["false_alarm_at_0.1"],
                                  novelty["false_alarm_rate"])
    np.testing.assert_array_equal(novelty["detection_at_0.1"],
                                  novelty["detection_rate"])
    assert (novelty[["false_alarm_at_0.01", "detection_at_0.05"]] == 0).all(
        axis=None)
    for column in ["auc", "detection_rate", "false_alarm_rate"] + rates:
        assert novelty[column].between(0, 1).all(), column
    for row in novelty.itertuples():
        assert row.n_novel == np.sum(y == row.held_out)
        assert row.n_known == (len(LABELS) - 1) * (5 - TRAIN_SIZE)


@pytest.mark.parametrize("score", ["neighbors", "prototype"])
@pytest.mark.parametrize("name", ["dba-dtw", "mean-rbf"])
def test_novelty_rows_equal_real_fits_without_the_type(data, configurations,
                                                       novelty, name, score):
    # Each row from a real fit on the other types (same split as the
    # classification's first split, same seed), scored with its own
    # score_samples and predict.
    X, y = data.data, np.asarray(data.target)
    (train, test), = stratified_splits(y, 1, TRAIN_SIZE, 1)
    # repeat 0's seed: the first child of SeedSequence(1)
    seed = int(np.random.SeedSequence(1).spawn(1)[0].generate_state(
        1, dtype=np.uint32)[0])
    for held_out in LABELS:
        fit_on = train[y[train] != held_out]
        known = [X[i] for i in test if y[i] != held_out]
        novel = [X[i] for i in np.flatnonzero(y == held_out)]
        clf = clone(configurations[name]).set_params(
            novelty_threshold="auto", novelty_score=score, random_state=seed,
        ).fit([X[i] for i in fit_on], y[fit_on])
        s_known, s_novel = clf.score_samples(known), clf.score_samples(novel)
        # Mann-Whitney form of the AUC: P(a novel sample scores lower).
        pairs = s_novel[:, None] - s_known[None, :]
        auc = np.mean(pairs < 0) + 0.5 * np.mean(pairs == 0)
        row = novelty[(novelty["configuration"] == name)
                      & (novelty["novelty_score"] == score)
                      & (novelty["held_out"] == held_out)].iloc[0]
        np.testing.assert_allclose(row["auc"], auc, rtol=1e-12)
        assert row["detection_rate"] == np.mean(
            clf.predict(novel) == clf.novelty_label_)
        assert row["false_alarm_rate"] == np.mean(
            clf.predict(known) == clf.novelty_label_)
        p_known, p_novel = clf.novelty_pvalues(known), clf.novelty_pvalues(novel)
        for alpha in (0.01, 0.1, 0.2):
            assert row[f"false_alarm_at_{alpha:g}"] == np.mean(p_known <= alpha)
            assert row[f"detection_at_{alpha:g}"] == np.mean(p_novel <= alpha)


def test_novelty_summary_pools_rates(novelty):
    summary = summarize_novelty(novelty).set_index(["configuration",
                                                    "novelty_score"])
    assert len(summary) == 4
    for key, group in novelty.groupby(["configuration", "novelty_score"]):
        row = summary.loc[key]
        assert row["n_held_out"] == len(LABELS)
        assert row["alpha"] == 0.1
        np.testing.assert_allclose(row["auc_mean"], group["auc"].mean())
        for column, n in (("detection_rate", "n_novel"),
                          ("false_alarm_rate", "n_known"),
                          ("false_alarm_at_0.2", "n_known")):
            flagged = np.sum(group[column] * group[n])
            np.testing.assert_allclose(row[column], flagged / group[n].sum())


# ------------------------------------------------------------ reproduce
def test_reproduce_equals_the_parts(data, configurations, tmp_path):
    subset = {k: configurations[k] for k in ("mean-rbf", "dba-dtw")}
    results = reproduce(data, n_repeats=2, train_size=TRAIN_SIZE,
                        configurations=subset, random_state=3,
                        out=tmp_path, progress=False)
    cls = run_classification(data, n_repeats=2, train_size=TRAIN_SIZE,
                             configurations=subset, random_state=3)
    nov = run_novelty(data, train_size=TRAIN_SIZE, configurations=subset,
                      random_state=3)
    pd.testing.assert_frame_equal(results["classification"], cls)
    pd.testing.assert_frame_equal(results["novelty"], nov)
    summary = results["summary"].set_index("configuration")
    np.testing.assert_array_equal(
        summary["accuracy_mean"],
        summarize_classification(cls).set_index("configuration")[
            "accuracy_mean"])
    novelty = summarize_novelty(nov)
    for score in ("neighbors", "prototype"):
        np.testing.assert_array_equal(
            summary[f"novelty_{score}_auc_mean"],
            novelty[novelty["novelty_score"] == score].set_index(
                "configuration")["auc_mean"])
    for name in ("results.csv", "results.md", "classification_runs.csv",
                 "novelty_runs.csv", "early_runs.csv", "figure2.png",
                 "novelty_calibration.png", "early.png"):
        assert (tmp_path / name).stat().st_size > 0, name
    pd.testing.assert_frame_equal(read_csv_exact(tmp_path / "early_runs.csv"),
                                  results["early"], check_dtype=False)
    written = read_csv_exact(tmp_path / "results.csv")
    pd.testing.assert_frame_equal(written, results["summary"],
                                  check_dtype=False)
    text = format_markdown(results)
    assert text == (tmp_path / "results.md").read_text(encoding="utf-8")
    assert "user-supplied" in text
    assert "| mean-rbf |" in text and "| dba-dtw |" in text


@pytest.mark.parametrize("preset", [None, "paper", "adverse"])
def test_default_data_is_described_as_simulated(monkeypatch, preset):
    import skpih.datasets

    asked = []

    def small_load(preset):
        asked.append(preset)
        return make_peg_in_hole(n_corrections=4, error_types=LABELS[:2],
                                random_state=0, preset=preset)

    monkeypatch.setattr(skpih.datasets, "load_peg_in_hole", small_load)
    results = reproduce(n_repeats=1, train_size=TRAIN_SIZE, progress=False,
                        preset=preset,
                        configurations={"dba-dtw": default_configurations(
                            **SMALL)["dba-dtw"]})
    assert asked == [preset or "paper"]
    text = format_markdown(results)
    for described in (results["settings"]["data"], text):
        assert "SIMULATED" in described
        assert f"preset={preset or 'paper'!r}" in described
        # agreement with the paper on the calibrated preset is by construction
        assert ("by construction" in described) == (preset != "adverse")


def test_preset_applies_to_the_embedded_data_only(data):
    for function in (run_classification, run_novelty, reproduce):
        with pytest.raises(ValueError, match="applies only with data=None"):
            function(data, preset="adverse")
    with pytest.raises(ValueError, match="preset must be one of"):
        run_classification(preset="recorded")


# ----------------------------------------------------------- bad input
def test_bad_arguments(data):
    with pytest.raises(ValueError, match="train_size=5 leaves no test"):
        run_classification(data, train_size=5)
    with pytest.raises(ValueError, match="n_repeats must be >= 1"):
        run_classification(data, n_repeats=0)
    with pytest.raises(TypeError, match="n_repeats must be an int"):
        run_classification(data, n_repeats=2.5)
    with pytest.raises(TypeError, match="data must be None"):
        run_classification(42)
    with pytest.raises(ValueError, match="one label per trajectory"):
        run_classification((data.data, data.target[:-1]))
    with pytest.raises(ValueError, match="configurations must not be empty"):
        run_classification(data, configurations={})
    with pytest.raises(TypeError, match=r"configurations\['x'\]"):
        run_classification(data, configurations={"x": "dba"})
    one_type = make_peg_in_hole(n_corrections=4, error_types=LABELS[:1],
                                random_state=0)
    with pytest.raises(ValueError, match="at least 2 error types"):
        run_novelty(one_type, train_size=TRAIN_SIZE)
    with pytest.raises(ValueError, match="needs train_size >= 2, got 1"):
        run_novelty(data, train_size=1)


def test_bad_results_tables():
    with pytest.raises(ValueError, match="y must be 1-D"):
        stratified_splits(np.zeros((4, 2)), train_size=1)
    with pytest.raises(ValueError, match="y is empty"):
        stratified_splits([])
    for function in (summarize_classification, summarize_novelty):
        with pytest.raises(TypeError, match="results must be the pandas"):
            function("abc")
        with pytest.raises(ValueError, match="results lacks the columns"):
            function(pd.DataFrame({"configuration": ["a"]}))
    with pytest.raises(TypeError, match="results must be the dict"):
        format_markdown("abc")
    with pytest.raises(ValueError, match="results lacks the keys"):
        format_markdown({})


# ------------------------------------------------------------ prototypes
def test_classification_rows_count_the_prototypes(classification):
    frame, _ = classification
    per_config = frame.groupby("configuration")["n_prototypes_mean"]
    assert (per_config.get_group("dba-dtw") == 1.0).all()
    assert (per_config.get_group("dba-dtw-k2") == 2.0).all()
    # one correction per type labels every training correction right: "auto"
    # takes no second mode
    assert (per_config.get_group("dba-dtw-auto") == 1.0).all()
    assert per_config.get_group("nn-dtw").isna().all()  # no prototypes


def test_reproduce_reports_the_prototypes_chosen_per_type(configurations):
    data = make_peg_in_hole(n_corrections=9, error_types=LABELS[:3],
                            random_state=0, preset="adverse")
    subset = {"dba-dtw-auto": configurations["dba-dtw-auto"],
              "dba-dtw": configurations["dba-dtw"]}
    results = reproduce(data, n_repeats=2, train_size=6, configurations=subset,
                        random_state=0, progress=False)
    chosen = results["prototypes"]
    assert list(chosen.columns) == ["configuration", "repeat", "error_type",
                                    "n_prototypes"]
    assert set(chosen["configuration"]) == {"dba-dtw-auto"}  # int k: not listed
    assert len(chosen) == 2 * 3
    assert chosen["n_prototypes"].between(1, 3).all()
    runs = results["classification"].set_index(["configuration", "repeat"])
    for repeat, rows in chosen.groupby("repeat"):
        assert runs.loc[("dba-dtw-auto", repeat), "n_prototypes_mean"] == \
            rows["n_prototypes"].mean()
    text = format_markdown(results)
    assert "## Prototypes per error type" in text
    for label, rows in chosen.groupby("error_type"):
        k = rows["n_prototypes"]
        assert f"| {label} | {k.mean():.2f} (" in text


def test_early_rows_cover_every_split_fraction_and_method(data, configurations):
    subset = {k: configurations[k] for k in ("mean-rbf", "dba-dtw", "nn-dtw")}
    results = reproduce(data, n_repeats=2, train_size=TRAIN_SIZE,
                        configurations=subset, random_state=3, progress=False)
    early = results["early"]
    # only the dba-dtw and nn-dtw fits are evaluated on prefixes
    assert set(early["configuration"]) == {"dba-dtw", "nn-dtw"}
    assert len(early) == 2 * 2 * 4 * 2
    assert sorted(set(early["fraction"])) == [0.25, 0.5, 0.75, 1.0]
    # predict on the whole correction is the classification experiment's
    cls = results["classification"].set_index(["configuration", "repeat"])
    whole = early[(early["fraction"] == 1.0) & (early["method"] == "predict")]
    for row in whole.itertuples():
        assert row.n_correct == cls.loc[(row.configuration, row.repeat),
                                        "n_correct"]
    summary = results["early_summary"]
    for name in ("dba-dtw", "nn-dtw"):
        rows = early[(early.configuration == name) & (early.fraction == 0.5)
                     & (early.method == "predict_prefix")]
        np.testing.assert_allclose(
            summary.set_index(["configuration", "fraction", "method"]).loc[
                (name, 0.5, "predict_prefix"), "accuracy_mean"],
            rows["accuracy"].mean())
    text = format_markdown(results)
    for name in ("dba-dtw", "nn-dtw"):
        assert f"## Early recognition ({name}, mean ± std over 2 splits)" \
            in text
    assert "| predict_prefix |" in text and "| 25% seen |" in text
    # the neighbours classifier has one novelty score, not a named one
    assert "| nn-dtw | - |" in text and "| nn-dtw | nan |" not in text


def test_prefixes_are_evaluated_in_the_first_repeats_only(data, configurations):
    from skpih.experiments._protocol import EARLY_REPEATS, classification_tasks

    X, y = data.data, np.asarray(data.target)
    splits = stratified_splits(y, 7, TRAIN_SIZE, 0)
    subset = {k: configurations[k] for k in ("mean-rbf", "dba-dtw", "nn-dtw")}
    tasks, rows = classification_tasks(X, y, subset, splits, list(range(7)),
                                       early=True)
    evaluated = [args[2] for _, args, _ in tasks]
    assert EARLY_REPEATS < 7
    assert evaluated == ([{"dba-dtw", "nn-dtw"}] * EARLY_REPEATS
                         + [set()] * (7 - EARLY_REPEATS))
    assert len(rows) == 7 * 3
    tasks, _ = classification_tasks(X, y, subset, splits, list(range(7)))
    assert all(args[2] == set() for _, args, _ in tasks)  # early=False


def test_run_classification_does_not_evaluate_prefixes(data, configurations):
    # early recognition is reproduce's: run_classification's rows stay as
    # they were (no prefix evaluation cost)
    results = run_classification(data, n_repeats=1, train_size=TRAIN_SIZE,
                                 configurations={"dba-dtw": configurations["dba-dtw"]})
    assert "fraction" not in results.columns


def test_content_keys_follow_content_not_identity():
    from skpih._core.averaging import AveragingSpec
    from skpih.experiments._tasks import content_key

    rng = np.random.default_rng(0)
    X = [rng.normal(size=(5, 3)) for _ in range(3)]
    key = content_key(["f", (X, "pose", AveragingSpec()), {"k": 1}])
    assert key == content_key(["f", ([x.copy() for x in X], "pose",
                                     AveragingSpec()), {"k": 1}])
    changed = [x.copy() for x in X]
    changed[1][2, 0] = np.nextafter(changed[1][2, 0], np.inf)
    others = [
        ["f", (changed, "pose", AveragingSpec()), {"k": 1}],
        ["f", (X, "pose", AveragingSpec(max_iter=3)), {"k": 1}],
        ["f", (X, "pose", AveragingSpec()), {"k": 1.0}],
        ["f", (tuple(X), "pose", AveragingSpec()), {"k": 1}],
        ["f", ([x.astype(np.float32) for x in X], "pose", AveragingSpec()),
         {"k": 1}],
        ["f", ([x.reshape(3, 5) for x in X], "pose", AveragingSpec()),
         {"k": 1}],
        ["g", (X, "pose", AveragingSpec()), {"k": 1}],
    ]
    keys = {content_key(parts) for parts in others}
    assert key not in keys and len(keys) == len(others)


def test_content_keys_of_frozen_dataclasses_need_no_joblib_hash(monkeypatch):
    """The averaging and comparison values that key a class's fit are keyed
    by their fields, without ``joblib.hash``, and still apart."""
    from skpih._core.averaging import AveragingSpec
    from skpih.classification._comparisons import DTWComparison
    from skpih.experiments import _tasks
    from skpih.experiments._tasks import content_key

    def refuse(*args, **kwargs):
        raise AssertionError("joblib.hash called")

    monkeypatch.setattr(_tasks.joblib, "hash", refuse)
    comparison = DTWComparison(metric="dtw", band=None, orientation_weight=1.0,
                               n_kernels=8, n_waypoints=30)
    parts = (comparison, AveragingSpec())
    assert content_key(parts) == content_key(
        (DTWComparison(metric="dtw", band=None, orientation_weight=1.0,
                       n_kernels=8, n_waypoints=30), AveragingSpec()))
    others = {
        content_key((DTWComparison(metric="qdtw", band=None,
                                   orientation_weight=1.0, n_kernels=8,
                                   n_waypoints=30), AveragingSpec())),
        content_key((DTWComparison(metric="dtw", band=3,
                                   orientation_weight=1.0, n_kernels=8,
                                   n_waypoints=30), AveragingSpec())),
        content_key((comparison, AveragingSpec(tol=1e-4))),
        content_key((comparison, None)),
    }
    assert content_key(parts) not in others and len(others) == 4


def test_task_memory_nested_calls_see_changes_between_outer_calls():
    """Arguments are keyed by content at every call: an array changed
    between two calls is keyed anew, in the outer and the nested call."""
    from skpih.experiments._tasks import TaskMemory

    memory = TaskMemory()
    calls = []

    def inner(a):
        calls.append("inner")
        return float(a.sum())

    def outer(a):
        calls.append("outer")
        return memory.cache(inner)(a) + memory.cache(inner)(a)

    a = np.arange(4.0)
    assert memory.cache(outer)(a) == 12.0
    assert calls == ["outer", "inner"]
    a[0] = 10.0
    assert memory.cache(outer)(a) == 32.0
    assert calls == ["outer", "inner", "outer", "inner"]


def test_tasks_carry_configurations_that_their_calls_seed():
    """The tasks hold each configuration as given (no clone while they are
    made); the task clones it, fixes random_state and shares its cache."""
    from skpih.classification import DBAPrototypeClassifier
    from skpih.experiments._protocol import (
        _classification_task,
        classification_tasks,
        seeded,
    )
    from skpih.experiments._tasks import TaskMemory

    configuration = DBAPrototypeClassifier(n_prototypes_per_class=2)
    X = [np.zeros((5, 3)) + i for i in range(4)]
    y = np.array([0, 0, 1, 1])
    tasks, rows = classification_tasks(X, y, {"k2": configuration},
                                       [(np.array([0, 2]), np.array([1, 3]))],
                                       [123])
    (function, args, n_fits), = tasks
    assert function is _classification_task and n_fits == 1 and len(rows) == 1
    assert args[0]["k2"] is configuration and args[1] == 123
    memory = TaskMemory()
    seen = seeded(args[0]["k2"], args[1], memory)
    assert seen is not configuration
    assert seen.random_state == 123 and seen.memory is memory
    assert configuration.random_state is None and configuration.memory is None
    # a user's own cache is kept
    own = TaskMemory()
    assert seeded(DBAPrototypeClassifier(memory=own), 1, memory).memory is own
