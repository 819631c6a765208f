"""DTW k-means: recovery of separated groups, determinism, small sets, errors;
the DTWKMeans estimator: scikit-learn's checks, tslearn's objective."""

import warnings

import numpy as np
import pytest
from sklearn.metrics import adjusted_rand_score
from sklearn.utils.estimator_checks import parametrize_with_checks

with warnings.catch_warnings():
    warnings.simplefilter("ignore")  # tslearn warns about a missing h5py
    from tslearn.clustering import TimeSeriesKMeans
    from tslearn.metrics import dtw as tslearn_dtw
    from tslearn.utils import to_time_series_dataset

from skpih.barycenters import dba, mean_trajectory
from skpih._core.kmeans import kmeans_plusplus, reseed_empty
from skpih.clustering import DTWKMeans, dtw_kmeans

FAST = dict(n_kernels=8, n_waypoints=20)


def _groups(rng, n_per_group=(4, 5), length_range=(40, 60), d=3):
    """Noisy, variably timed copies of one distinct shape per group."""
    shapes = [
        lambda s: np.column_stack([s, s, np.zeros_like(s)][:d]),
        lambda s: np.column_stack([np.sin(3 * s), -s, 1 - s][:d]),
        lambda s: np.column_stack([2 - s, np.cos(2 * s), s ** 2][:d]),
    ]
    X, labels = [], []
    for label, n in enumerate(n_per_group):
        for _ in range(n):
            m = int(rng.integers(*length_range))
            s = np.linspace(0.0, 1.0, m) ** rng.uniform(0.7, 1.4)  # warped time
            X.append(shapes[label](s) + 0.02 * rng.normal(size=(m, d)))
            labels.append(label)
    return X, np.array(labels)


@pytest.mark.parametrize("metric", ["dtw_per_axis", "dtw"])
@pytest.mark.parametrize("averaging", ["dba", "mean"])
def test_separated_groups_are_recovered(metric, averaging):
    rng = np.random.default_rng(0)
    X, truth = _groups(rng, (4, 5, 3))
    labels, centroids = dtw_kmeans(X, 3, metric=metric, averaging=averaging,
                                   random_state=0, **FAST)
    assert adjusted_rand_score(truth, labels) == 1.0
    assert centroids.shape == (3, 20, 3)


def test_centroids_are_the_averages_of_their_members():
    rng = np.random.default_rng(1)
    X, _ = _groups(rng)
    for averaging, average in (("dba", dba), ("mean", mean_trajectory)):
        labels, centroids = dtw_kmeans(X, 2, averaging=averaging,
                                       random_state=1, **FAST)
        for k in range(2):
            members = [x for x, c in zip(X, labels) if c == k]
            np.testing.assert_allclose(centroids[k], average(members, **FAST),
                                       atol=1e-12)


def test_poses_with_qdtw_and_quaternion_order():
    rng = np.random.default_rng(2)
    positions, truth = _groups(rng, (3, 3))
    X = []
    for p in positions:
        angle = np.linspace(0.0, 0.5, len(p))
        q = np.column_stack([np.cos(angle / 2), np.zeros((len(p), 2)),
                             np.sin(angle / 2)])
        X.append(np.hstack([p, q]))
    labels, centroids = dtw_kmeans(X, 2, metric="qdtw", orientation="qdtw",
                                   random_state=0, **FAST)
    assert adjusted_rand_score(truth, labels) == 1.0
    xyzw = [x[:, [0, 1, 2, 4, 5, 6, 3]] for x in X]
    labels_xyzw, centroids_xyzw = dtw_kmeans(
        xyzw, 2, metric="qdtw", orientation="qdtw", random_state=0,
        quaternion_order="xyzw", **FAST)
    np.testing.assert_array_equal(labels_xyzw, labels)
    np.testing.assert_allclose(centroids_xyzw,
                               centroids[:, :, [0, 1, 2, 4, 5, 6, 3]],
                               atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(centroids[:, :, 3:], axis=2),
                               1.0, atol=1e-12)


def test_deterministic_under_random_state():
    rng = np.random.default_rng(3)
    X, _ = _groups(rng, (4, 4, 4))
    first = dtw_kmeans(X, 3, n_init=3, random_state=7, **FAST)
    second = dtw_kmeans(X, 3, n_init=3, random_state=7, **FAST)
    np.testing.assert_array_equal(first[0], second[0])
    np.testing.assert_array_equal(first[1], second[1])


def test_fewer_trajectories_than_clusters():
    rng = np.random.default_rng(4)
    X, _ = _groups(rng, (1, 2))
    labels, centroids = dtw_kmeans(X, 5, **FAST)
    np.testing.assert_array_equal(labels, np.arange(3))
    assert centroids.shape == (3, 20, 3)
    for x, centroid in zip(X, centroids):
        np.testing.assert_allclose(centroid, dba([x], **FAST), atol=1e-12)


def test_as_many_clusters_as_trajectories():
    rng = np.random.default_rng(5)
    X, _ = _groups(rng, (2, 2))
    labels, _ = dtw_kmeans(X, 4, random_state=0, **FAST)
    assert sorted(labels.tolist()) == [0, 1, 2, 3]


def test_duplicated_trajectories_still_fill_every_cluster():
    rng = np.random.default_rng(6)
    X, _ = _groups(rng, (1, 1))
    labels, centroids = dtw_kmeans([X[0]] * 3 + [X[1]], 3, random_state=0,
                                   **FAST)
    assert set(labels.tolist()) == {0, 1, 2}
    assert centroids.shape[0] == 3


def test_kmeans_plusplus_never_picks_a_seed_twice():
    rng = np.random.RandomState(0)
    distances = np.zeros((5, 5))  # all points coincide
    for _ in range(10):
        seeds = kmeans_plusplus(distances, 5, rng)
        assert sorted(seeds.tolist()) == [0, 1, 2, 3, 4]


def test_kmeans_plusplus_prefers_far_points():
    # 0, 1 together, 2 far away: after seed 0 or 1, the next seed is 2
    distances = np.array([[0.0, 0.0, 9.0], [0.0, 0.0, 9.0], [9.0, 9.0, 0.0]])
    rng = np.random.RandomState(0)
    for _ in range(10):
        seeds = kmeans_plusplus(distances, 2, rng)
        assert 2 in seeds.tolist()


def test_empty_cluster_receives_the_farthest_point():
    labels = np.array([0, 0, 0, 1])
    own_distance = np.array([0.1, 0.9, 0.3, 5.0])  # 3 is a singleton
    np.testing.assert_array_equal(reseed_empty(labels, own_distance, 3),
                                  [0, 2, 0, 1])


@pytest.mark.parametrize("param, value", [
    ("n_clusters", 0), ("metric", "euclidean"), ("averaging", "median"),
    ("max_iter", 0), ("n_init", 0), ("max_iter_barycenter", 0),
    ("orientation", "slerp"), ("n_waypoints", 0),
])
def test_bad_parameters(param, value):
    rng = np.random.default_rng(7)
    X, _ = _groups(rng, (2, 2))
    kwargs = {"n_clusters": 2, param: value}
    with pytest.raises(ValueError, match=param):
        dtw_kmeans(X, **kwargs)


def test_qdtw_needs_poses():
    rng = np.random.default_rng(8)
    X, _ = _groups(rng, (2, 2))
    with pytest.raises(ValueError, match="metric='qdtw'"):
        dtw_kmeans(X, 2, metric="qdtw")
    with pytest.raises(ValueError, match="orientation='qdtw'"):
        dtw_kmeans(X, 2, orientation="qdtw")


def test_empty_set():
    with pytest.raises(ValueError, match="X is empty"):
        dtw_kmeans([], 2)


# --------------------------------------------------------------------------
# DTWKMeans
# --------------------------------------------------------------------------

OFF = dict(n_kernels=None, n_waypoints=None)


# the full suite, no expected failure (2-D input: a set of univariate series)
@parametrize_with_checks([
    DTWKMeans(n_clusters=3, **OFF),
    DTWKMeans(n_clusters=2, n_kernels=6, n_waypoints=12, averaging="mean"),
    DTWKMeans(n_clusters=2, metric="dtw", centroid_init="previous", n_init=2, **OFF),
])
def test_sklearn_compatible_clusterer(estimator, check):
    check(estimator)


@pytest.mark.parametrize("seed", range(4))
def test_same_objective_as_tslearn_from_the_same_initial_centres(seed):
    """With resampling off, tslearn's DBA start (the previous centroid) and
    the same initial centres, the k-means objective (sum of squared DTW
    distances to the own centroid, recomputed with tslearn's dtw) is
    tslearn's TimeSeriesKMeans(metric="dtw")'s, and so are labels and
    centres."""
    rng = np.random.default_rng(seed)
    X, _ = _groups(rng, (4, 5, 4), length_range=(25, 40), d=2)
    length = min(len(X[1]), len(X[6]), len(X[11]))
    init = np.stack([X[1][:length], X[6][:length], X[11][:length]])
    reference = TimeSeriesKMeans(n_clusters=3, metric="dtw", init=init.copy(),
                                 max_iter=50, tol=1e-12).fit(to_time_series_dataset(X))
    objective = sum(tslearn_dtw(x, reference.cluster_centers_[k]) ** 2
                    for x, k in zip(X, reference.labels_))
    km = DTWKMeans(n_clusters=3, metric="dtw", init=init, centroid_init="previous",
                   max_iter_barycenter=300, tol=0.0, max_iter=50, **OFF).fit(X)
    assert km.inertia_ == pytest.approx(objective, rel=1e-6)
    np.testing.assert_array_equal(km.labels_, reference.labels_)
    np.testing.assert_allclose(km.cluster_centers_, reference.cluster_centers_,
                               rtol=0, atol=1e-9)
    # tslearn's inertia_ is the mean of the same squared distances
    assert km.inertia_ / len(X) == pytest.approx(reference.inertia_, rel=1e-6)


def test_fitted_attributes_follow_scikit_learns_conventions():
    rng = np.random.default_rng(20)
    X, truth = _groups(rng, (4, 5, 4), d=2)
    km = DTWKMeans(n_clusters=3, metric="dtw", random_state=0, **OFF).fit(X)
    assert adjusted_rand_score(truth, km.labels_) == 1.0
    # distances to the centroids: tslearn's DTW to the (unpadded) centres
    centres = [c[~np.isnan(c).any(axis=1)] for c in km.cluster_centers_]
    expected = np.array([[tslearn_dtw(x, c) for c in centres] for x in X])
    np.testing.assert_allclose(km.transform(X), expected, rtol=1e-12)
    np.testing.assert_array_equal(km.labels_, np.argmin(expected, axis=1))
    np.testing.assert_array_equal(km.predict(X), km.labels_)
    np.testing.assert_array_equal(km.fit_predict(X), km.labels_)
    assert km.inertia_ == pytest.approx((expected.min(axis=1) ** 2).sum(), rel=1e-12)
    assert km.score(X) == pytest.approx(-km.inertia_, rel=1e-12)
    assert km.n_iter_ >= 1 and km.n_channels_in_ == 2 and km.layout_ == "generic"
    assert not hasattr(km, "n_features_in_")  # a list of trajectories, not a table
    # without resampling the centres keep their DBA start's length: NaN padded
    lengths = {len(c) for c in centres}
    assert km.cluster_centers_.shape[1] == max(lengths)


def test_centres_without_resampling_are_dba_of_their_members_from_the_medoid():
    rng = np.random.default_rng(21)
    X, _ = _groups(rng, (4, 5), d=3)
    km = DTWKMeans(n_clusters=2, random_state=1, **OFF).fit(X)
    for k, centre in enumerate(km.cluster_centers_):
        members = [x for x, c in zip(X, km.labels_) if c == k]
        expected = dba(members, **OFF)
        np.testing.assert_allclose(centre[: len(expected)], expected, rtol=1e-12)
        assert np.isnan(centre[len(expected):]).all()


def test_function_returns_inertia_and_iterations_on_request():
    rng = np.random.default_rng(22)
    X, _ = _groups(rng, (3, 3))
    labels, centroids, inertia, n_iter = dtw_kmeans(
        X, 2, random_state=0, return_inertia=True, return_n_iter=True, **FAST)
    km = DTWKMeans(n_clusters=2, random_state=0, **FAST).fit(X)
    np.testing.assert_array_equal(labels, km.labels_)
    np.testing.assert_array_equal(centroids, km.cluster_centers_)
    assert inertia == pytest.approx(km.inertia_, rel=1e-12) and n_iter == km.n_iter_
    assert len(dtw_kmeans(X, 2, random_state=0, **FAST)) == 2


def test_a_table_sets_n_features_in_and_fixes_the_width():
    rng = np.random.default_rng(23)
    X = np.cumsum(rng.normal(size=(12, 30)), axis=1)
    km = DTWKMeans(n_clusters=2, random_state=0, **OFF).fit(X)
    assert km.n_features_in_ == 30 and km.cluster_centers_.shape == (2, 30, 1)
    with pytest.raises(ValueError, match="X has 20 features, but DTWKMeans is "
                                         "expecting 30 features"):
        km.predict(X[:, :20])
    km.predict(list(X[:, :20]) + [X[0]])  # series of other lengths: a list


def test_verbose_shows_a_progress_bar_over_the_rounds(capsys):
    rng = np.random.default_rng(24)
    X, _ = _groups(rng, (3, 3))
    DTWKMeans(n_clusters=2, random_state=0, verbose=True, **FAST).fit(X)
    err = capsys.readouterr().err
    assert "DTW k-means" in err and "round" in err
    DTWKMeans(n_clusters=2, random_state=0, **FAST).fit(X)
    assert capsys.readouterr().err == ""


def test_memory_caches_centroids_and_changes_nothing(tmp_path):
    rng = np.random.default_rng(25)
    X, _ = _groups(rng, (3, 4))
    plain = DTWKMeans(n_clusters=2, random_state=0, **FAST).fit(X)
    cached = DTWKMeans(n_clusters=2, random_state=0, memory=str(tmp_path), **FAST)
    np.testing.assert_array_equal(cached.fit(X).cluster_centers_, plain.cluster_centers_)
    assert any(tmp_path.rglob("*.pkl"))
    np.testing.assert_array_equal(cached.fit(X).cluster_centers_, plain.cluster_centers_)


def test_poses_in_scalar_last_order():
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(26)
    X, _ = _groups(rng, (3, 3))
    poses = [np.hstack([x, Rotation.from_rotvec(np.outer(np.linspace(0, 1, len(x)),
                                                        [0, 0, 0.5 + k // 3])).as_quat()])
             for k, x in enumerate(X)]
    km = DTWKMeans(n_clusters=2, metric="qdtw", quaternion_order="xyzw", random_state=0,
                   **FAST).fit(poses)
    assert km.layout_ == "pose"
    np.testing.assert_allclose(np.linalg.norm(km.cluster_centers_[..., 3:], axis=-1), 1.0)
    with pytest.raises(ValueError,
                       match="X has 3 channels, but DTWKMeans was fitted on trajectories with 7 channels"):
        km.predict(X)


@pytest.mark.parametrize("params, X_size, match", [
    (dict(n_clusters=5), 4, "n_samples=4 should be >= n_clusters=5"),
    (dict(n_clusters=2, n_kernels=None), 6, "turn RBF resampling off together"),
    (dict(n_clusters=2, init=np.zeros((3, 10, 3))), 6,
     "init holds 3 initial centroids, but n_clusters=2"),
    (dict(n_clusters=2, init=np.zeros((2, 10, 2))), 6, "init has 2 channels, X has 3"),
    (dict(n_clusters=2, centroid_init="mean"), 6, "'centroid_init' parameter"),
    (dict(n_clusters=2, averaging="mean", **OFF), 6,
     "averaging='mean' without RBF resampling"),
    (dict(n_clusters=2, window=-1), 6, "window"),
])
def test_bad_parameters_of_the_estimator_are_named(params, X_size, match):
    rng = np.random.default_rng(27)
    X, _ = _groups(rng, (X_size // 2, X_size - X_size // 2))
    with pytest.raises(ValueError, match=match):
        DTWKMeans(**params).fit(X)


def test_parameters_are_validated_at_fit_after_set_params():
    rng = np.random.default_rng(28)
    X, _ = _groups(rng, (3, 3))
    km = DTWKMeans(n_clusters=2, **FAST).fit(X)
    with pytest.raises(ValueError, match="'n_kernels' parameter of DTWKMeans"):
        km.set_params(n_kernels=-1).fit(X)
