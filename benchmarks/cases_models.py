"""Cases on the models: (5) DBA, (6) end to end, (8) nearest-prototype pruning,
(12) scaling with the number of demonstrations, (14) the cost of the fitted
temperature.

Every case function takes ``(cfg, peers)`` and returns a list of
:class:`harness.Row`.
"""

import numpy as np

from . import peers as P
from .config import random_walks, warped_copies
from .harness import import_skpih_attr, measure, missing_row, peer_impls, skpih_impl, \
    timed_row


def case_dba(cfg, peers):
    """(5) DBA of N trajectories with the same initial barycenter and iterations.

    Fairness: every implementation starts from the same array (the first
    trajectory, as the paper does) and runs ``cfg.dba_iter`` updates with
    ``tol=0`` (no early stop unless the cost increases); the number of updates
    each made is read back (skpih: ``return_cost``; peers: their verbose
    output, untimed) and shown in the note. skpih's public ``dba`` also
    validates the input and RBF-normalises the result to 150 waypoints, so
    its result is not compared; the DBA loop alone (``dba_core``) is.
    """
    N, n, d = cfg.dba_shape
    X = random_walks(np.random.default_rng(cfg.seed + 5), N, n, d)
    trajectories = [np.ascontiguousarray(x) for x in X]
    init = trajectories[0].copy()
    k = cfg.dba_iter

    def core(f):
        return (lambda: f(trajectories, init, k, 0.0, -1)), (lambda out: out[0])

    def public(f):
        return (lambda: f(X, init=init, max_iter=k, tol=0.0, return_cost=True)), None

    impls = [
        skpih_impl("skpih DBA loop", "skpih", "skpih._core.averaging", "dba_core",
                   core, note="DBA loop only (no validation)"),
        skpih_impl("skpih dba", "skpih", "skpih.barycenters", "dba", public,
                   note="public: validation + DBA + RBF normalisation"),
    ]
    impls += peer_impls(peers, P.DBA, X, init, k)
    rows = measure("dba", f"{N} x {n} x {d}, {k} iterations", impls, cfg)
    for row in rows:
        if not row.ok:
            continue
        try:
            if row.impl.startswith("skpih"):
                from skpih._core.averaging import dba_core

                updates = len(dba_core(trajectories, init, k, 0.0, -1)[1]) - 1
            else:
                updates = P.dba_iterations(row.impl, X, init, k)
            row.note = f"{row.note}; {updates} updates".lstrip("; ")
        except Exception as exc:  # counting is informative only
            row.note = f"{row.note}; updates not counted ({type(exc).__name__})"
    return rows


def _embedded_types(n_types):
    """The embedded database, restricted to its first ``n_types`` error types
    (None: all)."""
    from skpih.datasets import load_peg_in_hole

    bunch = load_peg_in_hole()
    X, y = list(bunch.data), np.asarray(bunch.target)
    return (X, y) if n_types is None else _first_types(X, y, n_types)


def _embedded(cfg):
    """The embedded database, restricted to ``cfg.e2e_types`` types, split 7/3."""
    from skpih.experiments import stratified_splits

    X, y = _embedded_types(cfg.e2e_types)
    train, test = stratified_splits(y, n_repeats=1, train_size=7,
                                    random_state=cfg.seed)[0]
    return ([X[i] for i in train], y[train], [X[i] for i in test], y[test])


def _first_types(X, y, n_types):
    keep = np.isin(y, np.unique(y)[:n_types])
    return [x for x, k in zip(X, keep) if k], y[keep]


def case_end_to_end(cfg, peers):
    """(6) fit + predict of the paper's protocol (DBA + Eq. 3) on the embedded data.

    One 7/3 split per error type. skpih: ``DBAPrototypeClassifier(averaging="dba",
    metric="dtw_per_axis", averaging_params={"max_iter": M, "tol": 0})``;
    tslearn: the same protocol
    written with tslearn's DBA and ``cdist_dtw`` (benchmarks/tslearn_protocol.py),
    same medoid init, same M updates (tol=0 in both). The first (compile) call
    of each is a run on two types with one update. The note gives the test
    accuracy; the diff column, how many predictions differ from skpih's.
    """
    try:
        X_train, y_train, X_test, y_test = _embedded(cfg)
    except Exception as exc:
        status = f"not available: embedded data ({type(exc).__name__}: {exc})"[:200]
        return [missing_row("end_to_end", "skpih", "skpih", "embedded database", status)]
    M = cfg.e2e_max_iter
    n_types = len(np.unique(y_train))
    size = (f"{n_types} types, {len(X_train)} train + {len(X_test)} test "
            f"trajectories, {M} DBA updates")
    small_train = _first_types(X_train, y_train, 2)
    small_test = _first_types(X_test, y_test, 2)[0]

    def skpih_fit_predict(cls, **averaging):
        def run(X, y, Xt, **extra):
            return cls(averaging="dba", metric="dtw_per_axis",
                       averaging_params={**averaging, **extra}
                       ).fit(X, y).predict(Xt)

        return ((lambda: run(X_train, y_train, X_test)), np.asarray,
                lambda: run(*small_train, small_test, max_iter=1))

    def tslearn_fit_predict():
        from .tslearn_protocol import fit_predict

        return ((lambda: fit_predict(X_train, y_train, X_test, max_iter=M, tol=0.0)),
                np.asarray,
                lambda: fit_predict(*small_train, small_test, max_iter=1, tol=0.0))

    impls = [
        skpih_impl("skpih", "skpih", "skpih.classification", "DBAPrototypeClassifier",
                   lambda cls: skpih_fit_predict(cls, max_iter=M, tol=0.0)),
        skpih_impl("skpih (defaults: at most 30 updates, relative tol 1e-5)",
                   "reference",
                   "skpih.classification", "DBAPrototypeClassifier",
                   lambda cls: skpih_fit_predict(cls),
                   note="the default stop rule (relative tolerance), as users "
                        "run it; not the peers' settings", speedup=False),
    ]
    for name in peers:
        if name == "tslearn":
            impls += peer_impls([name], {"tslearn": tslearn_fit_predict})
        else:
            impls += peer_impls([name], {})

    def agreement(value, reference):
        return float(np.sum(np.asarray(value) != np.asarray(reference)))

    rows = measure("end_to_end", size, impls, cfg, diff=agreement)
    for row in rows:
        if row.ok and "value" in row.extra:
            accuracy = float(np.mean(row.extra["value"] == y_test))
            row.note = f"{row.note}; test accuracy {accuracy:.3f}".lstrip("; ")
            row.extra["diff_is_count"] = True
    return rows


def case_pruning(cfg, peers):
    """(8) ``nearest_prototypes`` for many queries with and without pruning.

    Prototypes: random walks; queries: time-warped noisy copies of random
    prototypes (see :func:`config.warped_copies`), so that every query has a
    clear nearest prototype, as in classification. The note and
    ``extra["fraction"]`` give the fraction of query-prototype pairs whose DTW
    recurrence was started (``return_n_computed``; early-abandoned ones
    included), the rest being skipped by the lower bounds. The window is a
    Sakoe-Chiba band as a fraction of the length (``window=0.1``).
    """
    f, reason = import_skpih_attr("skpih.metrics", "nearest_prototypes")
    rng = np.random.default_rng(cfg.seed + 8)
    L = cfg.pruning_length
    rows = []
    for window in cfg.pruning_windows:
        wlabel = "none" if window is None else str(window)
        for K in cfg.pruning_prototypes:
            protos = random_walks(rng, K, L, 3)
            queries, _ = warped_copies(rng, protos, cfg.pruning_queries)
            size = (f"{cfg.pruning_queries} queries x {K} prototypes, {L} x 3, "
                    f"{cfg.pruning_metric}, window {wlabel}")
            group = f"K={K}, window={wlabel}"
            results = {}
            for prune in (True, False):
                impl = "skpih prune=True" if prune else "skpih prune=False"
                kind = "skpih" if prune else "reference"
                if f is None:
                    rows.append(missing_row("pruning", impl, kind, size, reason, group))
                    continue

                def search(Q, Pr, prune=prune, window=window):
                    return f(Q, Pr, metric=cfg.pruning_metric, window=window,
                             prune=prune, return_n_computed=True)

                row, out = timed_row(
                    "pruning", impl, kind, size,
                    lambda s=search, Q=queries, Pr=protos: s(Q, Pr), cfg.repeats,
                    group=group, budget_s=cfg.budget_s, clock=cfg.clock,
                    warmup=lambda s=search, Q=queries[:2], Pr=protos[:2]: s(Q, Pr))
                if out is not None:
                    indices, distances, n_computed = out[0], out[1], out[-1]
                    fraction = float(np.sum(n_computed)) / (cfg.pruning_queries * K)
                    row.extra.update(fraction=fraction, K=K, window=wlabel, prune=prune)
                    row.note = (f"DTW recurrences run: {100 * fraction:.1f} % "
                                "of the pairs (early-abandoned ones included)")
                    results[prune] = (np.asarray(indices), np.asarray(distances))
                rows.append(row)
            if len(results) == 2:
                pruned, full = rows[-2], rows[-1]
                same = (np.array_equal(results[True][0], results[False][0])
                        and np.array_equal(results[True][1], results[False][1]))
                pruned.extra["speedup_pruning"] = full.median_s / pruned.median_s
                pruned.note += (f"; {pruned.extra['speedup_pruning']:.1f}x faster than "
                                "unpruned; " + ("identical results" if same else
                                                "RESULTS DIFFER from unpruned"))
    return rows


def _class_demonstrations(rng, n_classes, per_class, length):
    """``per_class`` warped noisy copies of each of ``n_classes`` random-walk
    prototypes (see :func:`config.warped_copies`), and their labels."""
    protos = random_walks(rng, n_classes, length, 3)
    X = np.concatenate([warped_copies(rng, protos[c:c + 1], per_class)[0]
                        for c in range(n_classes)])
    return X, np.repeat(np.arange(n_classes), per_class), protos


def log_log_slope(sizes, seconds):
    """Least-squares slope of ``log(seconds)`` against ``log(sizes)``."""
    return float(np.polyfit(np.log(sizes), np.log(seconds), 1)[0])


def case_scaling(cfg, peers):
    """(12) time against the number of demonstrations N, 10 per class (the
    paper's 10 corrections per error type: N / 10 classes, at least 2), random walks
    time-warped with noise: `DBAPrototypeClassifier().fit` with its defaults,
    and `predict` of a fixed set of queries with the pruned nearest-prototype
    search (the default `prune=True`) against its N / 10 prototypes. The
    slope of the log-log line fitted to each series says how the cost grows:
    1 is linear in N."""
    cls, reason = import_skpih_attr("skpih.classification", "DBAPrototypeClassifier")
    L, Q = cfg.scaling_length, cfg.scaling_queries
    if cls is None:
        return [missing_row("scaling", "skpih fit", "skpih", "", reason)]
    rng = np.random.default_rng(cfg.seed + 12)
    small_X, small_y, _ = _class_demonstrations(rng, 2, 3, L)
    rows = {"fit": [], "predict": []}
    for N in cfg.scaling_sizes:
        n_classes = max(2, N // 10)
        X, y, protos = _class_demonstrations(rng, n_classes, N // n_classes, L)
        queries = warped_copies(rng, protos, Q)[0]
        size = f"N = {N} demonstrations ({n_classes} classes), {L} x 3"
        group = f"N={N}"
        fit_row, clf = timed_row(
            "scaling", "skpih fit", "skpih", size, lambda X=X, y=y: cls().fit(X, y),
            cfg.repeats, group=group, warmup=lambda: cls().fit(small_X, small_y),
            budget_s=cfg.budget_s, clock=cfg.clock)
        rows["fit"].append(fit_row)
        if clf is None:
            continue
        predict_row, _ = timed_row(
            "scaling", "skpih predict (pruned)", "skpih",
            f"{Q} queries against {n_classes} prototypes",
            lambda clf=clf: clf.predict(queries), cfg.repeats, group=group,
            warmup=lambda clf=clf: clf.predict(queries[:2]),
            budget_s=cfg.budget_s, clock=cfg.clock)
        rows["predict"].append(predict_row)
        for r, series in ((fit_row, "fit"), (predict_row, "predict")):
            r.extra.update(N=N, series=series)
    for series, series_rows in rows.items():
        ok = [r for r in series_rows if r.ok and r.median_s > 0]
        if len(ok) >= 2:
            slope = log_log_slope([r.extra["N"] for r in ok],
                                  [r.median_s for r in ok])
            for r in ok:
                r.extra["slope"] = slope
            ok[-1].note = f"log-log slope over N: {slope:.2f}"
    return [r for pair in zip(rows["fit"], rows["predict"]) for r in pair] + \
        rows["fit"][len(rows["predict"]):]


def case_temperature(cfg, peers):
    """(14) the cost of probabilities at fit: `DBAPrototypeClassifier()` with
    its defaults (`temperature="auto"`, fitted at fit from each training
    demonstration's in-sample distances to every class's nearest prototype,
    its own scaled by m / (m - 1)) against `temperature=1.0` (a fixed
    temperature: no calibration), fit on `load_peg_in_hole()`; and the same
    with `averaging="mean"`. The note of the `"auto"` row gives its fit time
    over the fixed temperature's and the fitted temperature."""
    cls, reason = import_skpih_attr("skpih.classification", "DBAPrototypeClassifier")
    if cls is None:
        return [missing_row("temperature", "skpih", "skpih", "", reason)]
    try:
        X, y = _embedded_types(cfg.temperature_types)
    except Exception as exc:
        status = f"not available: embedded data ({type(exc).__name__}: {exc})"[:200]
        return [missing_row("temperature", "skpih", "skpih", "", status)]
    size = f"{len(X)} demonstrations of {len(np.unique(y))} types"
    small = _first_types(X, y, 2)
    rows = []
    for averaging in ("dba", "mean"):
        group = f"averaging={averaging}"
        pair = []
        for temperature in ("auto", 1.0):
            params = {} if averaging == "dba" else {"averaging": "mean"}
            if temperature != "auto":
                params["temperature"] = temperature
            impl = "DBAPrototypeClassifier(" + ", ".join(
                f"{k}={v!r}" for k, v in params.items()) + ")"
            row, clf = timed_row(
                "temperature", impl, "skpih" if temperature == "auto" else "reference",
                size, lambda p=params: cls(**p).fit(X, y), cfg.repeats, group=group,
                warmup=lambda p=params: cls(**p).fit(*small), budget_s=cfg.budget_s,
                clock=cfg.clock)
            if clf is not None:
                row.extra["temperature_"] = float(clf.temperature_)
            pair.append(row)
        auto, fixed = pair
        if auto.ok and fixed.ok:
            ratio = auto.median_s / fixed.median_s
            auto.extra["ratio_auto"] = ratio
            auto.note = (f"fit {ratio:.2f}x the time of temperature=1.0; fitted "
                         f"`temperature_` {auto.extra['temperature_']:.3g}")
        rows += pair
    return rows
