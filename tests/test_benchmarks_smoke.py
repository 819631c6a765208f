"""Smoke test of the benchmark harness (benchmarks/): tiny inputs, no timing assertions.

It checks that the harness runs every case, writes a table with the expected
columns, and reports a missing peer instead of crashing.
"""

import json
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks import peers as peer_adapters  # noqa: E402
from benchmarks.config import Config, band_cells, warped_copies  # noqa: E402
from benchmarks.harness import TABLE_COLUMNS, Row, fill_speedups, time_call  # noqa: E402
from benchmarks.report import markdown_table  # noqa: E402
from benchmarks.run import main  # noqa: E402
from benchmarks.suite import CASES, resolve_cases, run_cases  # noqa: E402

import _oracles as oracle  # noqa: E402  (tests/ is on sys.path)

BOGUS = "skpih_no_such_peer_module"


def tiny_config():
    return Config.quick(
        pairwise_shape=(4, 12, 3), pair_length=16, pose_length=12, dba_shape=(3, 10, 3),
        dba_iter=1, e2e_types=2, e2e_max_iter=1, window_lengths=(16, 6),
        window_radii=(0, 3, None), pruning_queries=5, pruning_prototypes=(2, 3),
        pruning_length=10, compile_length=8, compile_cold=False,
        scaling_sizes=(10, 20), scaling_queries=3, scaling_length=12,
        dask_repeats=2, dask_configurations=("mean-rbf",), temperature_types=2,
    )


# the cases that time other processes run apart (their own tests below)
IN_PROCESS = [name for name in CASES if name not in ("compile", "reproduce", "dask")]


def reference_dtw(a, b, radius=None):
    """The reference DTW (tslearn's band)."""
    return oracle.dtw(a, b, radius)


def _cells(line):
    return [c.strip() for c in line.strip().strip("|").split("|")]


def check_table(text):
    lines = [line for line in text.splitlines() if line.startswith("|")]
    assert _cells(lines[0]) == list(TABLE_COLUMNS)
    assert all(len(_cells(line)) == len(TABLE_COLUMNS) for line in lines)
    return lines


@pytest.fixture(scope="module")
def tiny_run():
    return run_cases(tiny_config(), cases=IN_PROCESS, peers=("dtaidistance", BOGUS),
                     log=None)


def test_every_case_reports_rows_and_a_bogus_peer_is_not_installed(tiny_run):
    rows, durations = tiny_run
    assert set(durations) == set(IN_PROCESS)
    assert {r.case for r in rows} == set(durations)
    bogus = [r for r in rows if r.impl == BOGUS]
    assert bogus and all(r.status == "not installed" for r in bogus)
    # the case functions themselves never failed as a whole, and every
    # skpih call ran (the peers may lack a function)
    assert not [r for r in rows if r.impl == "skpih" and r.size == ""]
    failed = [(r.case, r.impl, r.status) for r in rows
              if r.kind in ("skpih", "reference") and not r.ok]
    assert not failed


def test_table_has_the_expected_columns(tiny_run):
    rows, _ = tiny_run
    lines = check_table(markdown_table(rows))
    assert len(lines) == len(rows) + 2
    assert any("not installed" in line for line in lines)


def test_rows_that_ran_have_times(tiny_run):
    rows, _ = tiny_run
    for r in rows:
        if r.ok:
            assert r.median_s >= 0 and r.repeats >= 1


def test_main_writes_markdown_plots_and_json(tmp_path):
    code = main(["--quick", "--cases", "2", "7", "--repeats", "1", "--clock", "cpu",
                 "--peers", BOGUS, "--out", str(tmp_path)])
    assert code == 0
    md = (tmp_path / "benchmarks_results.md").read_text(encoding="utf-8")
    check_table(md)
    assert "not installed" in md and "## Machine" in md
    data = json.loads((tmp_path / "_static" / "bench" / "results.json").read_text())
    assert {r["case"] for r in data["rows"]} == {"single", "window"}
    assert all(r["status"] == "not installed" for r in data["rows"] if r["impl"] == BOGUS)


def test_from_json_rewrites_the_same_page(tmp_path):
    assert main(["--quick", "--cases", "2", "--peers", BOGUS, "--out", str(tmp_path)]) == 0
    page = tmp_path / "benchmarks_results.md"
    first = page.read_text(encoding="utf-8")
    page.unlink()
    results = tmp_path / "_static" / "bench" / "results.json"
    assert main(["--from-json", str(results)]) == 0
    assert page.read_text(encoding="utf-8") == first


def test_merge_into_replaces_the_rerun_case_only(tmp_path):
    assert main(["--quick", "--cases", "2", "4", "--peers", BOGUS,
                 "--out", str(tmp_path)]) == 0
    results = tmp_path / "_static" / "bench" / "results.json"
    before = json.loads(results.read_text())
    assert main(["--quick", "--cases", "4", "--peers", BOGUS,
                 "--merge-into", str(results)]) == 0
    after = json.loads(results.read_text())
    assert [r["case"] for r in after["rows"]] == [r["case"] for r in before["rows"]]
    single = [r for r in after["rows"] if r["case"] == "single"]
    assert single == [r for r in before["rows"] if r["case"] == "single"]
    assert "case qdtw rerun" in after["machine"]


def test_scaling_rows_have_sizes_and_slopes(tiny_run):
    rows, _ = tiny_run
    scaling = [r for r in rows if r.case == "scaling"]
    assert {r.extra["series"] for r in scaling} == {"fit", "predict"}
    assert sorted({r.extra["N"] for r in scaling}) == [10, 20]
    assert all("slope" in r.extra for r in scaling if r.ok)


def test_reproduce_case_times_runs_and_compares_their_tables(tmp_path):
    # a stand-in for `python -m skpih reproduce`: writes a results.md into
    # --out, the same each time (and a different one with a marker file)
    script = tmp_path / "fake_reproduce.py"
    script.write_text(
        "import pathlib, sys\n"
        "out = pathlib.Path(sys.argv[sys.argv.index('--out') + 1])\n"
        "out.mkdir(parents=True)\n"
        f"marker = pathlib.Path({str(tmp_path / 'differ')!r})\n"
        "text = '| table |' + ('x' if marker.exists() else '')\n"
        "marker.touch()\n"
        "(out / 'results.md').write_text(text)\n", encoding="utf-8")
    cfg = tiny_config()
    cfg.reproduce_command = [sys.executable, str(script)]
    cfg.reproduce_cold, cfg.reproduce_warm_runs = True, 2
    rows, _ = run_cases(cfg, cases=["reproduce"], peers=(), log=None)
    assert [r.impl for r in rows] == ["first run after installation", "warm run",
                                      "compile (first minus warm)"]
    assert all(r.ok and r.median_wall_s >= 0 or r.impl.startswith("compile")
               for r in rows)
    assert rows[1].repeats == 2 and not rows[1].extra["tables_identical"]
    assert "TABLES DIFFER" in rows[1].note


def test_temperature_rows_compare_auto_with_a_fixed_temperature(tiny_run):
    rows, _ = tiny_run
    temperature = [r for r in rows if r.case == "temperature"]
    assert [r.impl for r in temperature] == [
        "DBAPrototypeClassifier()", "DBAPrototypeClassifier(temperature=1.0)",
        "DBAPrototypeClassifier(averaging='mean')",
        "DBAPrototypeClassifier(averaging='mean', temperature=1.0)"]
    assert temperature[1].extra["temperature_"] == 1.0
    assert all(r.extra["ratio_auto"] > 0 for r in temperature[::2])


def test_pruning_gives_identical_results_with_and_without_pruning(tiny_run):
    rows, _ = tiny_run
    pruned = [r for r in rows if r.case == "pruning" and r.extra.get("prune")]
    assert pruned and all("identical results" in r.note for r in pruned)


@pytest.mark.timeout(600)
def test_dask_case_gives_the_local_table_on_a_warm_cluster():
    pytest.importorskip("distributed")
    rows, _ = run_cases(tiny_config(), cases=["dask"], peers=(), log=None)
    local, remote = rows
    assert local.ok and remote.ok, (local.status, remote.status)
    assert remote.extra["tables_identical"] and remote.extra["speedup_dask"] > 0
    assert "2 of 2 workers warm" in remote.note


def test_compile_case_runs_in_a_fresh_process():
    rows, _ = run_cases(tiny_config(), cases=["compile"], peers=(), log=None)
    assert rows and all(r.case == "compile" for r in rows)


def test_resolve_cases_by_name_and_number():
    assert resolve_cases(None) == list(CASES)
    assert resolve_cases(["1", "dba", 1]) == ["pairwise", "dba"]
    with pytest.raises(ValueError, match="unknown case"):
        resolve_cases(["nope"])


def test_time_call_budget_limits_repeats():
    calls = []
    timing = time_call(lambda: calls.append(1) or len(calls), 5, budget_s=0.0,
                       min_batch_s=0.0)
    assert timing.n_timed == 1 and timing.result == 2 and len(calls) == 2
    assert timing.median_wall_s >= 0 and timing.median_cpu_s >= 0


def test_time_call_times_short_calls_in_batches():
    calls = []
    timing = time_call(lambda: calls.append(1), 3, min_batch_s=1e-3)
    # first call, sizing call, then 3 batches of several calls each
    assert timing.n_timed == 3 and len(calls) > 2 + 3
    assert 0 <= timing.median_wall_s < 1e-3


def test_fill_speedups_uses_the_fastest_peer():
    rows = [Row("c", "skpih", "skpih", "", median_s=1.0),
            Row("c", "p1", "peer", "", median_s=4.0),
            Row("c", "p2", "peer", "", median_s=2.0),
            Row("c", "p3", "peer", "", status="not installed")]
    fill_speedups(rows)
    assert rows[0].extra["speedup"] == 2.0 and rows[0].extra["fastest_peer"] == "p2"
    assert "speedup" not in rows[3].extra


def test_band_cells_counts_tslearns_sakoe_chiba_band():
    masks = pytest.importorskip("tslearn.metrics")
    for n, m, r in [(10, 10, 0), (10, 10, 3), (8, 13, 2), (13, 8, 2), (6, 6, 20)]:
        mask = np.asarray(masks.sakoe_chiba_mask(n, m, radius=r))
        inside = mask if mask.dtype == bool else np.isfinite(mask)  # a 0/inf mask
        assert band_cells(n, m, r) == int(inside.sum())
    assert band_cells(5, 7, None) == 35


def test_warped_copies_shape_and_picks():
    rng = np.random.default_rng(0)
    protos = rng.standard_normal((3, 20, 2)).cumsum(axis=1)
    queries, picked = warped_copies(rng, protos, 7)
    assert queries.shape == (7, 20, 2) and set(picked) <= {0, 1, 2}


# peer adapters give the DTW of the reference on tiny inputs (those installed;
# the tslearn adapters are direct calls of tslearn's functions and tslearn's
# numba compile is slow, so they are left to the full benchmark's diff column)

def _walks(seed, *shape):
    return np.random.default_rng(seed).standard_normal(shape).cumsum(axis=-2)


@pytest.mark.parametrize("peer", ["aeon", "dtaidistance"])
def test_peer_adapters_agree_with_the_reference(peer):
    pytest.importorskip(peer)
    X = _walks(1, 3, 9, 2)
    fn, post = peer_adapters.PAIRWISE[peer](X)
    D = post(fn())
    for i in range(3):
        for j in range(i + 1, 3):
            assert D[i, j] == pytest.approx(reference_dtw(X[i], X[j]), rel=1e-10)
    a, b = X[0], X[1]
    for radius in (None, 0, 2):
        fn, post = peer_adapters.PAIR[peer](a, b, radius)
        assert post(fn()) == pytest.approx(reference_dtw(a, b, radius), rel=1e-10)
    fn, post = peer_adapters.PER_AXIS[peer](a, b)
    expected = np.sqrt(sum(reference_dtw(a[:, k], b[:, k]) ** 2 for k in range(2)))
    assert post(fn()) == pytest.approx(expected, rel=1e-10)


# -- benchmarks/calibration_proba.py -------------------------------------------


def test_calibration_error_matches_a_reliability_table():
    """ECE against its definition written out bin by bin (Guo et al.)."""
    from benchmarks.calibration_proba import expected_calibration_error

    rng = np.random.default_rng(50)
    proba = rng.dirichlet(np.full(3, 0.5), size=200)
    y = rng.integers(0, 3, size=200)
    classes = np.arange(3)
    confidence = proba.max(axis=1)
    correct = proba.argmax(axis=1) == y
    expected = 0.0
    for k in range(10):
        lo, hi = k / 10, (k + 1) / 10
        members = (confidence > lo) & (confidence <= hi)
        if members.any():
            expected += members.sum() / 200 * abs(
                correct[members].mean() - confidence[members].mean())
    assert expected_calibration_error(proba, y, classes) == pytest.approx(
        expected, rel=1e-12)
    # perfectly confident and right: no error
    assert expected_calibration_error(np.eye(3), classes, classes) == 0.0


def test_calibration_report_summarises_both_temperatures():
    import pandas as pd

    from benchmarks.calibration_proba import report

    rows = []
    for data, name in [("JapaneseVowels", "DBAPrototypeClassifier()"),
                       ("embedded, paper", "dba-dtw"),
                       ("embedded, paper", "mean-rbf")]:
        for t, ece in (("median", 0.5), ("auto", 0.03 if name != "mean-rbf" else 0.2)):
            rows.append({"data": data, "classifier": name, "temperature": t,
                         "accuracy": 0.9, "confidence": 0.8, "ECE": ece,
                         "NLL": 0.3, "T": 2.0 if t == "median" else 0.5,
                         "fit_s": 1.0 if t == "median" else 1.5})
    text = "\n".join(report(pd.DataFrame(rows), "python benchmarks/calibration_proba.py",
                            3, machine="the test machine"))
    assert text.startswith("# Calibration of predict_proba")
    assert "```\npython benchmarks/calibration_proba.py\n```" in text
    assert "Machine: the test machine." in text
    assert "| JapaneseVowels | 0.500 | 0.030 | 0.500 | 0.030 | " \
           "DBAPrototypeClassifier() |" in text
    assert "| embedded, paper | 0.500 | 0.030 | 0.500 | 0.200 | mean-rbf |" in text
    assert "| 0.250 | 1.50x |" in text  # T ratio, fit-time ratio
