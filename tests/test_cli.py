"""End-to-end tests of the ``skpih reproduce`` command."""

import os
import stat
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from _data import read_csv_exact  # tests/ is on sys.path
from test_files import read_only_file_system, umask  # noqa: F401 (fixtures)
from skpih.cli import main
from skpih.datasets import (
    load_trajectory_directory,
    make_peg_in_hole,
    save_trajectory_directory,
)
from skpih.experiments import OUTPUT_FILES, reproduce

LABELS = ["x-10_y+10_rx0_ry0_rz0", "x-10_y0_rx0_ry+10_rz0",
          "x+10_y0_rx0_ry0_rz0"]
OUTPUTS = ("results.csv", "results.md", "classification_runs.csv",
           "novelty_runs.csv", "figure2.png")
ROOT = Path(__file__).resolve().parents[1]

# three corrections of each type calibrate novelty on few leave-one-out
# scores: the experiments' classifiers say so
pytestmark = pytest.mark.filterwarnings(
    "ignore::skpih.exceptions.CalibrationWarning")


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
    return read_csv_exact(path)


def _as_read(frame):
    """``frame`` as a CSV file reads back: a column mixing numbers and
    strings (``n_prototypes_per_class``: 1, 2, "auto") reads as strings."""
    mixed = [c for c in frame if frame[c].dtype == object
             and len({type(v) for v in frame[c]}) > 1]
    return frame.astype({c: str for c in mixed})


def _check_outputs(out, expected):
    for name in OUTPUTS:
        assert (out / name).stat().st_size > 0, name
    assert (out / "figure2.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    pd.testing.assert_frame_equal(_read(out / "results.csv"),
                                  _as_read(expected["summary"]),
                                  check_dtype=False)
    pd.testing.assert_frame_equal(_read(out / "classification_runs.csv"),
                                  _as_read(expected["classification"]),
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
    (["reproduce", "--preset", "recorded"], "--preset: invalid choice: 'recorded'"),
    (["reproduce", "--preset", "paper", "--data", "somewhere"],
     "argument --data: not allowed with argument --preset"),
    ([], "the following arguments are required: command"),
])
def test_bad_arguments_exit_2(argv, message, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "usage: skpih" in err
    assert message in err


@pytest.mark.parametrize("argv, preset", [([], "paper"), (["--preset", "paper"], "paper"),
                                          (["--preset", "adverse"], "adverse")])
def test_preset_selects_the_embedded_data(monkeypatch, tmp_path, capsys, argv, preset):
    import skpih.experiments

    seen = {}

    def fake_reproduce(**kwargs):
        seen.update(kwargs)
        raise SystemExit(0)  # stop before any computation

    monkeypatch.setattr(skpih.experiments, "reproduce", fake_reproduce)
    with pytest.raises(SystemExit):
        main(["reproduce", "--out", str(tmp_path / "out"), *argv])
    # the data are loaded once, by the command, from the preset asked for
    assert seen["data"].preset.name == preset and "preset" not in seen
    assert f"preset={preset!r}" in seen["description"]
    assert f"preset={preset!r}" in capsys.readouterr().err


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
                                  _as_read(expected["summary"]),
                                  check_dtype=False)


# ------------------------------------------- checked before any computation
class _Stop(Exception):
    """Raised by a stand-in for the experiment: nothing may reach it."""


@pytest.fixture
def no_computation(monkeypatch):
    """Replace the experiment by a recorder that stops the command."""
    import skpih.experiments

    calls = []

    def recorder(**kwargs):
        calls.append(kwargs)
        raise _Stop

    monkeypatch.setattr(skpih.experiments, "reproduce", recorder)
    return calls


def _error_lines(err):
    """stderr without the notice on the simulated default data."""
    return [line for line in err.splitlines() if line and not line.startswith("Data:")]


@pytest.mark.parametrize("argv, message", [
    (["--seed", "-1"], "--seed: must be an integer from 0 to 2**32 - 1"),
    (["--seed", "1099511627776"], "got 1099511627776"),
])
def test_seeds_numpy_cannot_take_are_usage_errors(argv, message, no_computation, capsys):
    assert main(["reproduce", *argv]) == 2
    assert message in capsys.readouterr().err
    assert no_computation == []


@pytest.mark.parametrize("train_size", ["1", "10", "11"])
def test_train_size_is_checked_against_the_default_data(train_size, no_computation,
                                                        tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["reproduce", "--train-size", train_size, "--out", str(out)]) == 2
    lines = _error_lines(capsys.readouterr().err)
    assert lines == [f"skpih reproduce: error: --train-size {train_size}: the default "
                     "data has 10 corrections in its smallest error type "
                     f"{lines[0].split('error type ')[1].split(';')[0]}; the training "
                     "split needs at least 2 per type (novelty detection) and must "
                     "leave one for testing, so --train-size must be from 2 to 9."]
    assert no_computation == [] and not out.exists()


def test_an_existing_file_as_out_fails_before_computing(no_computation, tmp_path, capsys):
    (tmp_path / "results").write_text("not a folder")
    assert main(["reproduce", "--out", str(tmp_path / "results")]) == 2
    lines = _error_lines(capsys.readouterr().err)
    assert lines == [f"skpih reproduce: error: --out {str(tmp_path / 'results')!r} "
                     "exists and is not a folder."]
    assert no_computation == []


def test_an_unwritable_out_fails_before_computing(no_computation, tmp_path, capsys,
                                                  monkeypatch):
    out = tmp_path / "out"
    out.mkdir()
    real_access = os.access
    monkeypatch.setattr(os, "access", lambda path, mode, **kw: (
        False if Path(path) == out else real_access(path, mode, **kw)))
    assert main(["reproduce", "--out", str(out)]) == 2
    assert _error_lines(capsys.readouterr().err) == [
        f"skpih reproduce: error: --out {str(out)!r} is not writable."]
    assert no_computation == []


def test_a_read_only_out_fails_before_computing(no_computation, tmp_path, capsys,
                                               read_only_file_system):
    import errno

    out = tmp_path / "out"
    out.mkdir()
    read_only_file_system(out)
    assert main(["reproduce", "--out", str(out)]) == 2
    assert _error_lines(capsys.readouterr().err) == [
        f"skpih reproduce: error: --out {str(out)!r} is not writable "
        f"({os.strerror(errno.EROFS)})."]
    assert no_computation == [] and list(out.iterdir()) == []


def test_an_out_holding_other_files_fails_before_computing(no_computation, tmp_path,
                                                           capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / "results.csv").write_text("old")
    with pytest.raises(_Stop):  # only files skpih writes there: accepted
        main(["reproduce", "--out", str(out)])
    (out / "mine.txt").write_text("kept")
    assert main(["reproduce", "--out", str(out)]) == 2
    assert _error_lines(capsys.readouterr().err) == [
        f"skpih reproduce: error: --out {str(out)!r} holds 'mine.txt', which skpih "
        "does not write there; pass --overwrite to write there anyway (they are kept)."]
    assert len(no_computation) == 1
    with pytest.raises(_Stop):
        main(["reproduce", "--out", str(out), "--overwrite"])
    assert [call["overwrite"] for call in no_computation] == [False, True]


def test_train_size_on_recorded_data_is_the_same_clean_error(data_dir, no_computation,
                                                             capsys):
    assert main(["reproduce", "--data", str(data_dir), "--train-size", "10"]) == 2
    (line,) = _error_lines(capsys.readouterr().err)
    assert f"--train-size 10: --data {data_dir} has 5 corrections" in line
    assert no_computation == []


def test_jobs_beyond_the_cpus_are_clipped_with_a_notice(no_computation, capsys):
    from skpih.cli import _available_cpus

    with pytest.raises(_Stop):
        main(["reproduce", "--jobs", "100000"])
    cpus = _available_cpus()
    assert no_computation[0]["n_jobs"] == cpus
    assert (f"skpih reproduce: --jobs 100000 is more than the {cpus} CPUs available; "
            f"using {cpus}.") in capsys.readouterr().err.splitlines()


def test_jobs_within_the_cpus_are_passed_on(no_computation):
    for jobs in ("1", "-1"):
        with pytest.raises(_Stop):
            main(["reproduce", "--jobs", jobs])
    assert [call["n_jobs"] for call in no_computation] == [1, -1]


@pytest.mark.parametrize("cached", [False, True])
def test_a_first_run_says_once_that_it_compiles(no_computation, monkeypatch,
                                                capsys, tmp_path, cached):
    cache = tmp_path / "numba"
    if cached:  # what numba leaves after compiling the kernels
        (cache / "skpih" / "_kernels").mkdir(parents=True)
        (cache / "skpih" / "_kernels" / "sweep.pair_cost-1.py311.nbi").touch()
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(cache))
    with pytest.raises(_Stop):
        main(["reproduce", "--out", str(tmp_path / "out")])
    notices = [line for line in capsys.readouterr().err.splitlines()
               if "compiling the numba kernels" in line]
    assert len(notices) == (0 if cached else 1)


def test_version_prints_the_version(capsys):
    from skpih import __version__

    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"skpih {__version__}"


# --------------------------------------------------- interrupts and output
def test_an_interrupt_is_one_line_and_status_130(monkeypatch, capsys):
    import skpih.experiments

    def interrupted(**kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(skpih.experiments, "reproduce", interrupted)
    try:
        code = main(["reproduce"])
    except KeyboardInterrupt:
        pytest.fail("the interrupt escaped main()")
    assert code == 130
    assert _error_lines(capsys.readouterr().err) == ["skpih: interrupted."]


def test_ctrl_c_during_the_run_exits_130_without_a_traceback(data_dir, tmp_path):
    import signal

    env = dict(os.environ, PYTHONPATH=str(ROOT))
    child = subprocess.Popen(
        [sys.executable, "-m", "skpih", "reproduce", "--data", str(data_dir),
         "--repeats", "200", "--train-size", "3", "--out", str(tmp_path / "out")],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env, cwd=tmp_path)
    seen = ""
    while "skpih reproduce:" not in seen:  # the progress bar: computing
        char = child.stderr.read(1)
        assert char, seen
        seen += char
    child.send_signal(signal.SIGINT)
    _, err = child.communicate(timeout=300)
    assert child.returncode == 130
    assert "Traceback" not in seen + err
    assert (seen + err).rstrip().splitlines()[-1] == "skpih: interrupted."
    assert not (tmp_path / "out").exists()


def test_a_failure_writing_the_outputs_keeps_the_old_set(data_dir, tmp_path, capsys,
                                                          monkeypatch):
    import skpih.plotting

    out = tmp_path / "out"
    out.mkdir()
    for name in OUTPUTS:
        (out / name).write_text(f"old {name}")
    (out / "mine.txt").write_text("kept")

    def failing_plot(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(skpih.plotting, "plot_figure2", failing_plot)
    code = main(["reproduce", "--data", str(data_dir), "--repeats", "2",
                 "--train-size", "3", "--seed", "5", "--out", str(out), "--overwrite"])
    assert code == 1
    err = capsys.readouterr().err
    assert "Traceback" not in err
    errors = [line for line in err.splitlines() if "error" in line]
    assert len(errors) == 1 and err.rstrip().splitlines()[-1] == errors[0]
    assert errors[0].startswith(f"skpih reproduce: error: --out {out}: cannot write")
    assert sorted(p.name for p in out.iterdir()) == sorted([*OUTPUTS, "mine.txt"])
    for name in OUTPUTS:
        assert (out / name).read_text() == f"old {name}"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_outputs_replace_the_old_files_and_keep_other_files(data_dir, expected, tmp_path,
                                                            umask):
    out = tmp_path / "out"
    out.mkdir()
    for name in (*OUTPUTS, "generation.png", "generation_runs.csv"):
        (out / name).write_text("old")
    (out / ".results.csv.0123456789ab.skpih-tmp").write_text("left by a killed run")
    (out / "mine.txt").write_text("kept")
    umask(0o027)
    assert main(["reproduce", "--data", str(data_dir), "--repeats", "2", "--train-size",
                 "3", "--seed", "5", "--out", str(out), "--overwrite"]) == 0
    _check_outputs(out, expected)
    assert (out / "mine.txt").read_text() == "kept"
    # recorded data: no generation experiment, its files from another run removed
    written = [name for name in OUTPUT_FILES if not name.startswith("generation")]
    assert sorted(p.name for p in out.iterdir()) == sorted([*written, "mine.txt"])
    assert {stat.S_IMODE((out / name).stat().st_mode) for name in written} == {0o640}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]
