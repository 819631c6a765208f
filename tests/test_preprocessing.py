"""The three transformers: scikit-learn conventions, RBF equivalence, hemispheres."""

import pickle

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation
from sklearn.base import clone
from sklearn.exceptions import NotFittedError
from sklearn.neighbors import NearestCentroid
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import FunctionTransformer
from sklearn.utils.estimator_checks import parametrize_with_checks

from skpih.preprocessing import QuaternionHemisphere, RBFResampler, RBFWeightEncoder
from skpih.rbf import rbf_decode, rbf_encode

# The full suite, no expected failure: a 2-D input is a table of univariate
# series, its width is n_features_in_ (checked by transform after fit).
@parametrize_with_checks(
    [RBFResampler(), RBFWeightEncoder(), RBFWeightEncoder(flatten=True),
     QuaternionHemisphere()],
)
def test_sklearn_compatible_transformer(estimator, check):
    check(estimator)


# -- data --------------------------------------------------------------------


def poses(n_samples, seed):
    """A smooth pose trajectory, quaternion scalar first."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 1.0, n_samples)[:, None]
    start = Rotation.random(random_state=seed)
    turn = Rotation.from_rotvec(t * rng.normal(size=3) * 0.5)
    q = (start * turn).as_quat(scalar_first=True)
    return np.hstack([np.sin(3 * t + rng.normal(size=3)), q])


def pose_set(seed=0, lengths=(40, 55, 70)):
    return [poses(n, seed + i) for i, n in enumerate(lengths)]


def flatten(W):
    return W.reshape(len(W), -1)


# -- RBFResampler / RBFWeightEncoder -----------------------------------------


@pytest.mark.parametrize("parametrization", ["time", "arc_length"])
def test_resampler_equals_encode_then_decode(parametrization):
    X = pose_set()
    resampler = RBFResampler(
        n_kernels=10, n_waypoints=30, parametrization=parametrization
    )
    out = resampler.fit_transform(X)
    assert out.shape == (3, 30, 7)
    for traj, res in zip(X, out):
        w = rbf_encode(traj, n_kernels=10, parametrization=parametrization)
        expected = rbf_decode(w, n_waypoints=30)
        np.testing.assert_allclose(res, expected, rtol=1e-12, atol=1e-14)


def test_encoder_equals_rbf_encode():
    X = pose_set(1)
    W = RBFWeightEncoder(n_kernels=12).fit_transform(X)
    assert W.shape == (3, 12, 7)
    for traj, w in zip(X, W):
        expected = rbf_encode(traj, n_kernels=12)
        np.testing.assert_allclose(w, expected, rtol=1e-12, atol=1e-14)


def test_input_kinds():
    X = pose_set(2)
    padded = np.full((3, 80, 7), np.nan)
    for i, t in enumerate(X):
        padded[i, : len(t)] = t
    resampler = RBFResampler(n_waypoints=20)
    np.testing.assert_array_equal(resampler.transform(padded), resampler.transform(X))
    series = np.random.default_rng(3).normal(size=(5, 60))  # 2-D: univariate
    out = resampler.transform(series)
    assert out.shape == (5, 20)
    np.testing.assert_allclose(out[2], rbf_decode(rbf_encode(series[2]), 20)[:, 0])
    assert RBFWeightEncoder(n_kernels=8).transform(series).shape == (5, 8)
    # a list of 1-D series of one length is a table too (scikit-learn's 2-D
    # data); of different lengths, a set of univariate trajectories
    assert resampler.transform(list(series)).shape == (5, 20)
    assert resampler.transform([series[0], series[1, :40]]).shape == (2, 20, 1)


def test_scalar_last_order_in_and_out():
    X = pose_set(4)
    xyzw = [t[:, [0, 1, 2, 4, 5, 6, 3]] for t in X]
    a = RBFResampler(n_waypoints=25).transform(X)
    b = RBFResampler(n_waypoints=25, quaternion_order="xyzw").transform(xyzw)
    np.testing.assert_allclose(b, a[..., [0, 1, 2, 4, 5, 6, 3]], rtol=1e-12, atol=1e-14)
    W = RBFWeightEncoder(quaternion_order="xyzw").transform(xyzw)
    expected = RBFWeightEncoder().transform(X)[..., [0, 1, 2, 4, 5, 6, 3]]
    np.testing.assert_allclose(W, expected)


def test_resampled_quaternions_are_unit():
    out = RBFResampler().transform(pose_set(5))
    np.testing.assert_allclose(np.linalg.norm(out[..., 3:], axis=-1), 1.0, rtol=1e-14)


@pytest.mark.parametrize("transformer", [RBFResampler(), RBFWeightEncoder()])
def test_stateless_transformers_check_channels_after_fit(transformer):
    X = pose_set(6)
    transformer.transform(X)  # no fit needed
    transformer.fit(X)
    assert transformer.n_channels_in_ == 7
    assert not hasattr(transformer, "n_features_in_")  # not a table
    assert transformer.layout_ == "pose"
    with pytest.raises(ValueError, match="X has 3 channels, but .* with 7 channels"):
        transformer.transform([t[:, :3] for t in X])


@pytest.mark.parametrize("cls", [RBFResampler, RBFWeightEncoder])
def test_bad_parameters(cls):
    with pytest.raises(ValueError, match="'n_kernels' parameter"):
        cls(n_kernels=0).fit(pose_set())
    with pytest.raises(ValueError, match="'parametrization' parameter"):
        cls(parametrization="speed").transform(pose_set())  # also unfitted
    with pytest.raises(ValueError, match="layout='pose' needs 7 channels"):
        cls(layout="pose").fit([np.zeros((5, 3))])


def test_bad_input():
    with pytest.raises(ValueError, match=r"X\[1\] has NaN or inf at sample 2"):
        bad = np.array([[0, 0, 0], [1, 1, 1], [np.nan, 0, 0], [1, 1, 1.0]])
        RBFResampler().fit([np.zeros((5, 3)), bad])
    with pytest.raises(TypeError, match="sparse input is not supported"):
        from scipy.sparse import csr_matrix

        RBFWeightEncoder().transform(csr_matrix(np.eye(3)))


# -- QuaternionHemisphere -----------------------------------------------------


def test_learned_reference_is_the_markley_mean_of_all_quaternions():
    X = pose_set(7)
    hemi = QuaternionHemisphere().fit(X)
    all_q = np.concatenate([t[:, 3:] for t in X])
    expected = Rotation.from_quat(all_q, scalar_first=True).mean()
    expected = expected.as_quat(scalar_first=True)
    assert abs(hemi.reference_ @ expected) == pytest.approx(1.0, abs=1e-10)
    assert hemi.n_channels_in_ == 7 and hemi.layout_ == "pose"


def test_whole_trajectories_are_flipped_into_the_reference_hemisphere():
    X = pose_set(8, lengths=(30, 30, 30, 30))
    X[1] = X[1] * [1, 1, 1, -1, -1, -1, -1]
    X[3] = X[3] * [1, 1, 1, -1, -1, -1, -1]
    reference = [1.0, 0.0, 0.0, 0.0]
    Xt = QuaternionHemisphere(reference=reference).fit_transform(X)
    assert isinstance(Xt, list)
    for before, after in zip(X, Xt):
        np.testing.assert_array_equal(after[:, :3], before[:, :3])
        mean = Rotation.from_quat(after[:, 3:], scalar_first=True).mean()
        q_mean = mean.as_quat(scalar_first=True)
        # whole trajectory: every sample flipped or none
        ratio = after[:, 3:] / before[:, 3:]
        assert np.allclose(ratio, 1.0) or np.allclose(ratio, -1.0)
        # the mean is in the reference hemisphere (sign of the samples)
        sign = np.sign(np.sum(after[:, 3:] @ q_mean))
        assert sign * q_mean @ reference >= 0
        assert (np.sum(after[1:, 3:] * after[:-1, 3:], axis=1) >= 0).all()


@settings(max_examples=30, deadline=None)
@given(st.lists(st.booleans(), min_size=50, max_size=50), st.booleans())
def test_output_does_not_depend_on_input_signs(flips, flip_all):
    traj = poses(50, 9)
    flipped = traj.copy()
    flipped[np.array(flips), 3:] *= -1
    if flip_all:
        flipped[:, 3:] *= -1
    hemi = QuaternionHemisphere().fit([traj])
    expected = hemi.transform([traj])[0]
    np.testing.assert_allclose(hemi.transform([flipped])[0], expected, atol=1e-15)


def test_reference_in_scalar_last_order():
    X = pose_set(10)
    xyzw = [t[:, [0, 1, 2, 4, 5, 6, 3]] for t in X]
    ref = np.array([0.6, 0.0, 0.8, 0.0])  # wxyz
    a = QuaternionHemisphere(reference=ref).fit(X)
    b = QuaternionHemisphere(reference=ref[[1, 2, 3, 0]], quaternion_order="xyzw")
    b.fit(xyzw)
    np.testing.assert_allclose(b.reference_, a.reference_[[1, 2, 3, 0]])
    for ta, tb in zip(a.transform(X), b.transform(xyzw)):
        np.testing.assert_allclose(tb, ta[:, [0, 1, 2, 4, 5, 6, 3]])


def test_given_reference_is_normalised():
    hemi = QuaternionHemisphere(reference=[2.0, 0.0, 0.0, 0.0]).fit(pose_set())
    np.testing.assert_array_equal(hemi.reference_, [1.0, 0.0, 0.0, 0.0])


def test_padded_array_in_padded_array_out():
    X = pose_set(11)
    padded = np.full((3, 90, 7), np.nan)
    for i, t in enumerate(X):
        padded[i, : len(t)] = -t if i == 1 else t
    out = QuaternionHemisphere().fit_transform(padded)
    assert out.shape == padded.shape
    assert np.isnan(out).sum() == np.isnan(padded).sum()
    unpadded = [p[: len(t)] for p, t in zip(padded, X)]
    as_list = QuaternionHemisphere().fit(X).transform(unpadded)
    for i, t in enumerate(as_list):
        np.testing.assert_array_equal(out[i, : len(t)], t)


def test_identity_for_non_pose_data():
    rng = np.random.default_rng(12)
    X = [rng.normal(size=(n, 3)) for n in (10, 20)]
    hemi = QuaternionHemisphere().fit(X)
    assert hemi.reference_ is None
    for a, b in zip(hemi.transform(X), X):
        np.testing.assert_array_equal(a, b)
    generic = rng.normal(size=(4, 15, 7))
    out = QuaternionHemisphere(layout="generic").fit_transform(generic)
    np.testing.assert_array_equal(out, generic)
    series = rng.normal(size=(6, 9))
    np.testing.assert_array_equal(QuaternionHemisphere().fit_transform(series), series)


def test_hemisphere_errors():
    with pytest.raises(NotFittedError):
        QuaternionHemisphere().transform(pose_set())
    with pytest.raises(ValueError, match=r"one quaternion of shape \(4,\)"):
        QuaternionHemisphere(reference=np.eye(4)).fit(pose_set())
    with pytest.raises(ValueError, match="reference contains a zero-norm quaternion"):
        QuaternionHemisphere(reference=[0.0, 0, 0, 0]).fit(pose_set())
    with pytest.raises(ValueError, match="'quaternion_order' parameter"):
        QuaternionHemisphere(quaternion_order="WXYZ").fit(pose_set())
    hemi = QuaternionHemisphere().fit(pose_set())
    with pytest.raises(ValueError, match="X has 3 channels"):
        hemi.transform([np.zeros((4, 3))])


# -- pipelines, clone, pickle -------------------------------------------------


def two_classes(seed=0):
    X = pose_set(seed, lengths=(40, 50, 60, 45, 55, 65))
    for t in X[3:]:
        t[:, :3] += 2.0
    return X, np.array([0, 0, 0, 1, 1, 1])


def test_pipeline_with_a_scikit_learn_classifier():
    X, y = two_classes()
    pipe = make_pipeline(
        QuaternionHemisphere(),
        RBFWeightEncoder(n_kernels=10),
        FunctionTransformer(flatten),
        NearestCentroid(),
    )
    assert (pipe.fit(X, y).predict(X) == y).all()
    pipe.set_params(rbfweightencoder__n_kernels=5)
    assert pipe.fit(X, y).named_steps["nearestcentroid"].centroids_.shape == (2, 35)


@pytest.mark.parametrize(
    "transformer",
    [
        RBFResampler(n_waypoints=40, parametrization="arc_length"),
        RBFWeightEncoder(n_kernels=9),
        QuaternionHemisphere(),
    ],
)
def test_clone_and_pickle_round_trip(transformer):
    X = pose_set(13)
    fitted = clone(transformer).fit(X)
    assert clone(transformer).get_params() == transformer.get_params()
    loaded = pickle.loads(pickle.dumps(fitted))
    for a, b in zip(loaded.transform(X), fitted.transform(X)):
        np.testing.assert_array_equal(a, b)


# -- robustness ---------------------------------------------------------------


@st.composite
def trajectory_sets(draw):
    """Random sets: 1-4 trajectories of 1-300 samples, 1/3/7/12 channels."""
    d = draw(st.sampled_from([1, 3, 7, 12]))
    lengths = draw(st.lists(st.integers(1, 300), min_size=1, max_size=4))
    seed = draw(st.integers(0, 2**32 - 1))
    scale = draw(st.sampled_from([1e-9, 1.0, 1e6]))
    rng = np.random.default_rng(seed)
    X = []
    for n in lengths:
        t = scale * np.cumsum(rng.normal(size=(n, d)), axis=0)
        if draw(st.booleans()):
            t[:] = t[0]  # motionless
        if d == 7:  # random signs and norms of the quaternions
            t[:, 3:] = rng.normal(size=(n, 4)) * rng.uniform(0.1, 10, (n, 1))
        X.append(t)
    return X


# random sets: short ones of many channels, long walks far from the origin
@pytest.mark.filterwarnings("ignore::skpih.exceptions.AxisOrderWarning")
@pytest.mark.filterwarnings("ignore::skpih.exceptions.UnitWarning")
@settings(max_examples=40, deadline=None)
@given(trajectory_sets(), st.sampled_from(["time", "arc_length"]))
def test_random_sets_give_finite_outputs_independent_of_padding(X, parametrization):
    import warnings

    padded = np.full((len(X), max(len(t) for t in X) + 2, X[0].shape[1]), np.nan)
    for i, t in enumerate(X):
        padded[i, : len(t)] = t
    # the quaternions of trajectory_sets have random norms: poses when asked
    layout = "pose" if X[0].shape[1] == 7 else "auto"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # motionless fallback
        for transformer in (
            RBFResampler(n_waypoints=20, parametrization=parametrization,
                         layout=layout),
            RBFWeightEncoder(n_kernels=10, parametrization=parametrization,
                             layout=layout),
        ):
            out = transformer.fit_transform(X)
            assert np.isfinite(out).all()
            np.testing.assert_array_equal(transformer.transform(padded), out)
    hemi = QuaternionHemisphere(layout=layout).fit(X)
    out = hemi.transform(padded)
    assert out.shape == padded.shape
    assert np.isfinite(np.concatenate(hemi.transform(X))).all()
    if X[0].shape[1] == 7:
        for t in hemi.transform(X):
            np.testing.assert_allclose(np.linalg.norm(t[:, 3:], axis=1), 1.0)


# -- flat RBF weights for tabular estimators ------------------------------------


def test_flatten_gives_the_weights_kernel_by_kernel():
    X = pose_set(5)
    W = RBFWeightEncoder(n_kernels=6).fit_transform(X)
    flat = RBFWeightEncoder(n_kernels=6, flatten=True).fit(X)
    Wf = flat.transform(X)
    assert Wf.shape == (3, 6 * 7)
    for i, x in enumerate(X):  # column k * 7 + c: kernel k, channel c
        np.testing.assert_array_equal(Wf[i].reshape(6, 7), rbf_encode(x, n_kernels=6))
    np.testing.assert_array_equal(Wf, W.reshape(3, -1))
    names = flat.get_feature_names_out()
    assert names.tolist()[:8] == ["w0_x", "w0_y", "w0_z", "w0_qw", "w0_qx", "w0_qy",
                                  "w0_qz", "w1_x"]
    assert len(names) == Wf.shape[1]
    scalar_last = RBFWeightEncoder(n_kernels=2, flatten=True, quaternion_order="xyzw")
    xyzw = [t[:, [0, 1, 2, 4, 5, 6, 3]] for t in X]
    assert scalar_last.fit(xyzw).get_feature_names_out()[3] == "w0_qx"
    with pytest.raises(ValueError, match="use flatten=True"):
        RBFWeightEncoder().fit(X).get_feature_names_out()


def test_flat_weights_feed_a_scaler_and_a_logistic_regression():
    from sklearn.linear_model import LogisticRegression
    from sklearn.model_selection import cross_val_score
    from sklearn.pipeline import Pipeline
    from sklearn.preprocessing import StandardScaler

    from skpih.datasets import load_peg_in_hole

    data = load_peg_in_hole()
    X, y = data.data[:40], data.target[:40]
    pipe = Pipeline([
        ("hemisphere", QuaternionHemisphere()),
        ("weights", RBFWeightEncoder(n_kernels=8, flatten=True)),
        ("scale", StandardScaler()),
        ("logistic", LogisticRegression(max_iter=2000)),
    ])
    pipe.fit(X, y)
    assert pipe.named_steps["scale"].n_features_in_ == 8 * 7
    assert pipe.predict(X).shape == (40,)
    # the reference: the same columns built by hand, then the same estimators
    W = np.stack([rbf_encode(t, n_kernels=8).ravel()
                  for t in QuaternionHemisphere().fit_transform(X)])
    reference = make_pipeline(StandardScaler(), LogisticRegression(max_iter=2000))
    np.testing.assert_allclose(pipe.predict_proba(X), reference.fit(W, y).predict_proba(W),
                               rtol=1e-9, atol=1e-12)
    scores = cross_val_score(pipe, X, y, cv=2)
    assert np.isfinite(scores).all()


# -- RBFResampler without resampling -------------------------------------------


def test_resampler_off_returns_the_validated_trajectories_padded():
    from skpih._utils.validation import check_trajectories, to_nan_padded

    X = pose_set(6)
    X[1] = X[1] * [1, 1, 1, -2, -2, -2, -2]  # not unit: the converter's job
    off = RBFResampler(n_kernels=None, n_waypoints=None, layout="pose")
    expected = to_nan_padded(check_trajectories(X, layout="pose")[0])
    np.testing.assert_array_equal(off.fit_transform(X), expected)
    series = np.random.default_rng(8).normal(size=(4, 25))
    np.testing.assert_array_equal(
        RBFResampler(n_kernels=None, n_waypoints=None).fit_transform(series), series)
    with pytest.raises(ValueError, match="turn RBF resampling off together"):
        RBFResampler(n_kernels=None).transform(X)


def test_parameters_are_validated_at_every_transform():
    X = pose_set(7)
    resampler = RBFResampler().fit(X)
    resampler.set_params(n_kernels=-1)
    with pytest.raises(ValueError, match="'n_kernels' parameter of RBFResampler"):
        resampler.transform(X)


def test_n_features_in_is_the_width_of_a_table_as_in_the_classifiers():
    from skpih import DBAPrototypeClassifier

    series = np.random.default_rng(9).normal(size=(6, 40))
    y = np.repeat([0, 1], 3)
    for transformer in (RBFResampler(n_waypoints=10), RBFWeightEncoder(n_kernels=5),
                        QuaternionHemisphere()):
        transformer.fit(series)
        classifier = DBAPrototypeClassifier(n_kernels=5, n_waypoints=10,
                                            averaging_params={"max_iter": 2})
        assert transformer.n_features_in_ == classifier.fit(series, y).n_features_in_ == 40
        with pytest.raises(ValueError, match="X has 30 features, but .* is expecting 40"):
            transformer.transform(series[:, :30])
        transformer.transform([series[0, :30], series[1]])  # a list: any lengths
        transformer.fit(pose_set(8))  # trajectories: no n_features_in_
        assert not hasattr(transformer, "n_features_in_")
