"""End-to-end tests of the ``skpih reproduce`` command."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from skpih.cli import main
from skpih.datasets import (
    load_trajectory_directory,
    make_peg_in_hole,
    save_trajectory_directory,
)
from skpih.experiments import reproduce

LABELS = ["x-10_y+10_rx0_ry0_rz0", "x-10_y0_rx0_ry+10_rz0",
          "x+10_y0_rx0_ry0_rz0"]
OUTPUTS = ("results.csv", "results.md", "classification_runs.csv",
           "novelty_runs.csv", "figure2.png")
ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def data_dir(tmp_path_factory):
    path = tmp_path_factory.mktemp("recorded")
    # 20 Hz keeps the default classifiers (DBA on raw samples) fast here.
    data = make_peg_in_hole(n_corrections=5, error_types=LABELS,
                            sampling_rate=20.0, random_state=0)
    save_trajectory_directory(path, data.data, data.target)
    return path


@pytest.fixture(scope="module")
def expected(data_dir):
    return reproduce(load_trajectory_directory(data_dir), n_repeats=2,
                     train_size=3, random_state=5, progress=False)


def _read(path):
    return pd.read_csv(path, float_precision="round_trip")


def _check_outputs(out, expected):
    for name in OUTPUTS:
        assert (out / name).stat().st_size > 0, name
    assert (out / "figure2.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    pd.testing.assert_frame_equal(_read(out / "results.csv"),
                                  expected["summary"], check_dtype=False)
    pd.testing.assert_frame_equal(_read(out / "classification_runs.csv"),
                                  expected["classification"],
                                  check_dtype=False)
    novelty = _read(out / "novelty_runs.csv")
    np.testing.assert_array_equal(novelty["auc"], expected["novelty"]["auc"])


def test_main_end_to_end(data_dir, expected, tmp_path, capsys):
    out = tmp_path / "out"
    code = main(["reproduce", "--data", str(data_dir), "--repeats", "2",
                 "--train-size", "3", "--seed", "5", "--out", str(out)])
    assert code == 0
    _check_outputs(out, expected)
    captured = capsys.readouterr()
    assert "| dba-dtw |" in captured.out
    assert "recorded trajectories from the directory" in captured.out
    assert "skpih reproduce" in captured.err  # the tqdm bar


def test_python_m_skpih_end_to_end(data_dir, expected, tmp_path):
    out = tmp_path / "out"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    completed = subprocess.run(
        [sys.executable, "-m", "skpih", "reproduce", "--data", str(data_dir),
         "--repeats", "2", "--train-size", "3", "--seed", "5", "--out",
         str(out), "--jobs", "2"],
        capture_output=True, text=True, env=env, cwd=tmp_path, timeout=600,
    )
    assert completed.returncode == 0, completed.stderr
    _check_outputs(out, expected)
    assert "## Classification accuracy" in completed.stdout


@pytest.mark.parametrize("argv, message", [
    (["reproduce", "--repeats", "0"], "--repeats: must be >= 1, got 0"),
    (["reproduce", "--repeats", "-3"], "--repeats: must be >= 1, got -3"),
    (["reproduce", "--repeats", "many"], "expected an integer, got 'many'"),
    (["reproduce", "--seed", "1.5"], "--seed: expected an integer"),
    (["reproduce", "--jobs", "0"], "--jobs: must be a positive number"),
    (["reproduce", "--train-size", "0"], "--train-size: must be >= 1"),
    (["reproduce", "--unlisted", "skip"],
     "--unlisted: invalid choice: 'skip'"),
    (["reproduce", "--bogus"], "unrecognized arguments: --bogus"),
    (["frobnicate"], "invalid choice: 'frobnicate'"),
    ([], "the following arguments are required: command"),
])
def test_bad_arguments_exit_2(argv, message, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "usage: skpih" in err
    assert message in err


def test_help_exits_0(capsys):
    assert main(["reproduce", "--help"]) == 0
    assert "SIMULATED" in capsys.readouterr().out


def test_bad_data_directory_prints_reader_error(tmp_path):
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(Exception) as info:
        load_trajectory_directory(empty)
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    completed = subprocess.run(
        [sys.executable, "-m", "skpih", "reproduce", "--data", str(empty),
         "--out", str(tmp_path / "out")],
        capture_output=True, text=True, env=env, cwd=tmp_path, timeout=300,
    )
    assert completed.returncode == 2
    assert "Traceback" not in completed.stderr
    assert str(info.value) in completed.stderr
    assert not (tmp_path / "out").exists()


def test_data_that_do_not_fit_the_split(data_dir, tmp_path, capsys):
    code = main(["reproduce", "--data", str(data_dir), "--train-size", "5",
                 "--out", str(tmp_path / "out")])
    assert code == 2
    err = capsys.readouterr().err
    assert (f"--train-size 5: --data {data_dir} has 5 corrections in its "
            "smallest error type") in err
    assert "must be from 2 to 4" in err


def test_unlisted_files_are_an_error_unless_told(data_dir, expected,
                                                 tmp_path, capsys):
    import shutil

    recorded = tmp_path / "recorded"
    shutil.copytree(data_dir, recorded)
    (recorded / "forces_0.csv").write_text("t,fx\n0.0,1.0\n")
    argv = ["reproduce", "--data", str(recorded), "--repeats", "2",
            "--train-size", "3", "--seed", "5"]
    assert main(argv + ["--out", str(tmp_path / "a")]) == 2
    assert "forces_0.csv" in capsys.readouterr().err
    assert not (tmp_path / "a").exists()
    out = tmp_path / "b"
    assert main(argv + ["--out", str(out), "--unlisted", "ignore"]) == 0
    pd.testing.assert_frame_equal(_read(out / "results.csv"),
                                  expected["summary"], check_dtype=False)
