"""DTW k-means: recovery of separated groups, determinism, small sets, errors."""

import numpy as np
import pytest
from sklearn.metrics import adjusted_rand_score

from skpih.barycenters import dba, mean_trajectory
from skpih._core.kmeans import kmeans_plusplus, reseed_empty
from skpih.clustering import dtw_kmeans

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
