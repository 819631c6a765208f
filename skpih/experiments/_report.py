"""The whole experiment and its report: tables, markdown, files (private)."""

import contextlib
import os
from numbers import Integral
from pathlib import Path

import numpy as np
import pandas as pd

from .._utils.files import check_output_folder, replace_files
from ..generation import summarize_leave_type_out
from ._configurations import (
    DESCRIPTION_COLUMNS,
    SIMILARITY_NAMES,
    check_configurations,
    default_configurations,
)
from ._novelty import (
    NOVELTY_CONFIGURATIONS,
    check_novelty,
    novelty_frame,
    novelty_tasks,
    summarize_novelty,
)
from ._protocol import (
    PREFIX_FRACTIONS,
    classification_frame,
    classification_tasks,
    draw_seeds,
    early_frame,
    embedded_description,
    load,
    prototypes_frame,
    summarize_classification,
    summarize_early,
)
from ._tasks import run_tasks


def _percent(mean, std=np.nan):
    if pd.isna(mean):
        return "-"
    if pd.isna(std):
        return f"{100 * mean:.2f} %"
    return f"{100 * mean:.2f} ± {100 * std:.2f} %"


def _markdown_table(header, rows):
    lines = ["| " + " | ".join(header) + " |",
             "|" + "|".join(" --- " for _ in header) + "|"]
    lines += ["| " + " | ".join(str(cell) for cell in row) + " |"
              for row in rows]
    return "\n".join(lines)


def format_markdown(results):
    """Render the tables of :func:`reproduce` as markdown.

    Parameters
    ----------
    results : dict of pandas.DataFrame
        The output of :func:`reproduce` (keys ``"classification_summary"``
        and ``"novelty_summary"``, and the ``"settings"`` Series).

    Returns
    -------
    text : str
        A markdown document: the data source and settings, the accuracy
        table next to the paper's values, the novelty table and, if the
        results have ``"prototypes"`` rows, the number of prototypes chosen
        per error type.

    Examples
    --------
    >>> from skpih.experiments import default_configurations, format_markdown, reproduce
    >>> from skpih.datasets import make_peg_in_hole
    >>> data = make_peg_in_hole(n_corrections=4, random_state=0,
    ...     error_types=["x-10_y+10_rx0_ry0_rz0", "x-10_y0_rx0_ry+10_rz0"])
    >>> results = reproduce(data, n_repeats=2, train_size=3, progress=False,
    ...     configurations={"mean-dtw": default_configurations(
    ...         n_waypoints=30, n_kernels=8)["mean-dtw"]})
    >>> text = format_markdown(results)
    >>> [line for line in text.splitlines() if line.startswith("## ")]
    ['## Classification accuracy (mean ± std over 2 splits)', '## Novelty detection (leave one error type out, one split each)']
    """
    keys = ("settings", "classification_summary", "novelty_summary")
    if not isinstance(results, dict):
        raise TypeError(
            f"results must be the dict returned by reproduce, got "
            f"{type(results).__name__}."
        )
    missing = [key for key in keys if key not in results]
    if missing:
        raise ValueError(
            f"results lacks the keys {missing} of the dict returned by "
            f"reproduce."
        )
    settings = results["settings"]
    cls = results["classification_summary"]
    nov = results["novelty_summary"]
    # the paper's values belong next to the preset that models its database
    paper = bool(settings.get("paper_preset", False))
    lines = [
        "# skpih reproduce: Goerz et al., section 3",
        "",
        f"Data: {settings['data']}.",
        "",
        f"Protocol: per error type a random split into {settings['train_size']}"
        f" training corrections and the rest as test corrections "
        f"({settings['n_test']} test corrections in total); "
        f"{settings['n_repeats']} random splits, seed "
        f"{settings['random_state']}.",
        "",
        f"## Classification accuracy (mean ± std over "
        f"{settings['n_repeats']} splits)",
        "",
        _markdown_table(
            ["configuration", "averaging", "similarity", "prototypes/type",
             "accuracy", "min", "max"]
            + (["paper (one split)"] if paper else []),
            [[r.configuration, r.averaging,
              SIMILARITY_NAMES.get(r.similarity, r.similarity),
              r.n_prototypes_per_class,
              _percent(r.accuracy_mean, r.accuracy_std),
              _percent(r.accuracy_min), _percent(r.accuracy_max)]
             + ([_percent(r.paper_accuracy)] if paper else [])
             for r in cls.itertuples()],
        ),
        "",
        "## Novelty detection (leave one error type out, one split each)",
        "",
        "Conformal thresholds (`novelty_threshold=\"auto\"`) at the nominal "
        "false-alarm rate shown; ROC AUC of the normalised novelty scores, "
        "novel types as the positive class; rates pooled over the held-out "
        "types.",
        "",
        _markdown_table(
            ["configuration", "novelty score", "ROC AUC (mean ± std)",
             "detection rate", "false-alarm rate", "nominal rate"],
            [[r.configuration,
              r.novelty_score if isinstance(r.novelty_score, str) else "-",
              f"{r.auc_mean:.3f} ± {r.auc_std:.3f}",
              _percent(r.detection_rate), _percent(r.false_alarm_rate),
              _percent(r.alpha)]
             for r in nov.itertuples()],
        ),
        "",
    ]
    early = results.get("early_summary")
    if early is not None and len(early):
        lines += _early_section(early)
    generation = results.get("generation_summary")
    if generation is not None and len(generation):
        lines += _generation_section(generation)
    prototypes = results.get("prototypes")
    if prototypes is not None and len(prototypes):
        lines += _prototypes_section(prototypes, settings["n_repeats"])
    return "\n".join(lines)


def _early_section(early):
    """Markdown lines: accuracy on unfinished corrections."""
    lines = []
    for name, rows in early.groupby("configuration", sort=False):
        cells = {(r.fraction, r.method): _percent(r.accuracy_mean, r.accuracy_std)
                 for r in rows.itertuples()}
        fractions = [f for f in PREFIX_FRACTIONS
                     if (f, "predict_prefix") in cells]
        lines += [
            f"## Early recognition ({name}, mean ± std over "
            f"{int(rows['n_repeats'].max())} splits)",
            "",
            "Accuracy when only the beginning of each test correction has been "
            "seen: `predict_prefix` (open-end DTW against the beginnings of "
            "the training corrections) and `predict` on the same prefix.",
            "",
            _markdown_table(
                ["method", *(f"{f:.0%} seen" for f in fractions)],
                [[method, *(cells[(f, method)] for f in fractions)]
                 for method in ("predict_prefix", "predict")]),
            "",
        ]
    return lines


def _generation_section(summary):
    """Markdown lines: the corrections generated for held-out error types."""
    return [
        "## Generation (leave one error type out)",
        "",
        "Each error type's correction generated from the other types' "
        "corrections for its error pose "
        "(`skpih.generation.evaluate_leave_type_out`): the per-axis DTW to the "
        "nearest real correction of the type over the median between two of "
        "them (below 1: as close as a second demonstration), the end-point "
        "error and the geometric check (the peg tip never below the surface "
        "outside the hole, the path ending inserted), for "
        "`StrategyGenerator()`; `benchmarks/generation.py` compares it with "
        "baselines.",
        "",
        _markdown_table(
            ["generator", "normalised DTW (median)", "normalised DTW (worst)",
             "end error (median)", "geometric check passed"],
            [[r.generator, f"{r.median_normalized_dtw:.3f}",
              f"{r.max_normalized_dtw:.3f}",
              f"{r.median_end_position_error_mm:.2f} mm, "
              f"{r.median_end_orientation_error_deg:.2f}°",
              _percent(r.geometric_ok_rate)] for r in summary.itertuples()]),
        "",
    ]


def _prototypes_section(prototypes, n_repeats):
    """Markdown lines: the number of prototypes chosen per error type."""
    names = list(dict.fromkeys(prototypes["configuration"]))
    table = {}
    for (name, label), rows in prototypes.groupby(
            ["configuration", "error_type"], sort=False):
        k = rows["n_prototypes"]
        spread = f"{k.min()}" if k.min() == k.max() else f"{k.min()}-{k.max()}"
        table.setdefault(label, {})[name] = f"{k.mean():.2f} ({spread})"
    return [
        "## Prototypes per error type (`n_prototypes_per_class=\"auto\"`)",
        "",
        f"Number of prototypes chosen for each error type: mean over the "
        f"{n_repeats} splits (range).",
        "",
        _markdown_table(["error type", *names],
                        [[label, *(cells.get(n, "-") for n in names)]
                         for label, cells in sorted(table.items())]),
        "",
    ]


def _summary(classification_summary, novelty_summary):
    """One row per configuration: accuracy and, per novelty score, novelty
    results (columns ``novelty_<score>_<column>``)."""
    summary = classification_summary
    own = [c for c in DESCRIPTION_COLUMNS if c != "configuration"]
    for score, rows in novelty_summary.groupby("novelty_score", sort=False,
                                                dropna=False):
        prefix = "novelty_" if pd.isna(score) else f"novelty_{score}_"
        rows = rows.drop(columns=own + ["novelty_score"]).rename(
            columns=lambda c: c if c == "configuration" else prefix + c)
        summary = summary.merge(rows, on="configuration", how="left")
    return summary


def reproduce(data=None, n_repeats=20, train_size=7, configurations=None,
              random_state=0, out=None, n_jobs=None, progress=True, *,
              description=None, preset=None, overwrite=False):
    """Run the whole experiment: classification, novelty and Figure 2.

    Parameters
    ----------
    data : None, str, path, Bunch or tuple (X, y), default=None
        As in :func:`run_classification`; ``None`` is the embedded
        **simulated** data set.
    n_repeats : int, default=20
        Number of random splits of the classification experiment.
    train_size : int, default=7
        Training corrections per error type.
    configurations : None, list of str or dict of str to estimator, \
            default=None
        As in :func:`run_classification`, used by both experiments.
    random_state : int, RandomState instance or None, default=0
        Seed. The results equal those of :func:`run_classification` and
        :func:`run_novelty` called with the same seed.
    out : None, str or path, default=None
        If given, a directory (created if needed) that receives
        ``results.csv`` (the ``"summary"`` table), ``results.md``
        (:func:`format_markdown`), ``classification_runs.csv``,
        ``novelty_runs.csv``, ``early_runs.csv``, ``figure2.png``
        (:func:`skpih.plotting.plot_figure2`), ``novelty_calibration.png``
        (:func:`skpih.plotting.plot_novelty_calibration`) and ``early.png``
        (:func:`skpih.plotting.plot_early_recognition`), and for simulated
        data of three error types or more ``generation_runs.csv`` and
        ``generation.png`` (:func:`skpih.plotting.plot_generated_correction`;
        for other data, these two are removed if there): the names of
        :data:`OUTPUT_FILES`. Before any computation it is checked to be a
        folder (or creatable) in which files can be created and to hold
        nothing but these files, unless ``overwrite``. The files are written
        only after the computation succeeded: each first to a temporary name
        ``.<name>.<hex>.skpih-tmp`` in ``out``, and once all are written,
        each moved onto its name by ``os.replace``, in the order of
        :data:`OUTPUT_FILES`. An error while writing leaves the previous
        files as they were. A process killed while the temporaries are
        written leaves the previous files and some temporaries (deleted by
        the next run); killed during the moves, it leaves the first files
        of the new set and the others of the previous one. Each file is
        always complete, old or new, never a mix.
    n_jobs : int or None, default=None
        Number of joblib workers (processes by default; see
        ``joblib.parallel_config`` for threads or dask); each repeat
        (all configurations on its split) is one task, and so is each
        configuration of the novelty experiment.
    progress : bool, default=True
        Show one tqdm progress bar over all fits on stderr.
    description : str or None, default=None
        How the report names the data; by default derived from ``data``
        (the embedded default is described as simulated).
    preset : {"paper", "adverse"} or None, default=None
        As in :func:`run_classification`.
    overwrite : bool, default=False
        Write into an ``out`` that holds other files than those of
        :data:`OUTPUT_FILES` (they are kept).

    Returns
    -------
    results : dict
        ``"classification"`` (:func:`run_classification`),
        ``"classification_summary"`` (:func:`summarize_classification`),
        ``"prototypes"`` (the number of prototypes of every error type in
        every fit of a configuration with ``n_prototypes_per_class="auto"``:
        columns ``configuration``, ``repeat``, ``error_type``,
        ``n_prototypes``), ``"early"`` (accuracy of the ``dba-dtw``
        configuration's fits on the first 25, 50, 75 and 100 % of every test
        correction, by ``predict_prefix`` and by ``predict`` on the prefix:
        columns ``configuration``, ``repeat``, ``fraction``, ``method``,
        ``n_correct``, ``n_test``, ``accuracy``), ``"early_summary"`` (their
        mean and standard deviation), ``"novelty"`` (:func:`run_novelty`),
        ``"novelty_summary"``
        (:func:`summarize_novelty`), ``"summary"`` (both summaries, one row
        per configuration) and ``"settings"`` (a pandas Series: data source,
        whether the data are the embedded ``paper`` preset (``paper_preset``:
        the report then shows the paper's single-split accuracies beside
        them), n_repeats, train_size, n_test, random_state).

    Examples
    --------
    >>> from skpih.experiments import default_configurations, format_markdown, reproduce
    >>> from skpih.datasets import make_peg_in_hole
    >>> data = make_peg_in_hole(n_corrections=4, random_state=0,
    ...     error_types=["x-10_y+10_rx0_ry0_rz0", "x-10_y0_rx0_ry+10_rz0"])
    >>> results = reproduce(data, n_repeats=2, train_size=3, progress=False,
    ...     configurations={"dba-dtw": default_configurations(
    ...         n_waypoints=30, n_kernels=8, averaging_params={"max_iter": 3})["dba-dtw"]})
    >>> results["summary"][["configuration", "n_repeats",
    ...                     "novelty_neighbors_n_held_out"]]
      configuration  n_repeats  novelty_neighbors_n_held_out
    0       dba-dtw          2                             2
    """
    if out is not None:  # before any computation
        check_output_folder(out, OUTPUT_FILES, overwrite=overwrite, name="out")
    paper = _models_the_paper(data, preset)
    if data is None:  # loaded here: the generation needs the simulated set-up
        from ..datasets import load_peg_in_hole

        data = load_peg_in_hole(preset="paper" if preset is None else preset)
        if description is None:
            description = embedded_description(data.preset.name)
        preset = None
    X, y, source, error_types = load(data, preset)
    configurations = check_configurations(configurations)
    splits, seeds = draw_seeds(random_state, n_repeats, train_size, y)
    check_novelty(y, train_size)
    cls_tasks, cls_rows = classification_tasks(X, y, configurations,
                                               splits, seeds, early=True)
    novelty_configurations = (
        {name: configurations[name] for name in NOVELTY_CONFIGURATIONS
         if name in configurations}
        if set(configurations) == set(default_configurations())
        else configurations)
    nov_tasks, nov_rows = novelty_tasks(X, y, novelty_configurations,
                                        splits[0], seeds[0])
    gen_tasks = generation_tasks(data, random_state)
    # the novelty tasks are the longest: they start first
    done = run_tasks(nov_tasks + gen_tasks + cls_tasks, n_jobs, progress)
    generation = done[len(nov_rows)] if gen_tasks else None
    done = done[:len(nov_rows)] + done[len(nov_rows) + len(gen_tasks):]
    novelty = novelty_frame(nov_rows, done[:len(nov_rows)],
                            list(novelty_configurations))
    classification = classification_frame(cls_rows, done[len(nov_rows):])
    results = {
        "classification": classification,
        "prototypes": prototypes_frame(cls_rows, done[len(nov_rows):]),
        "early": early_frame(cls_rows, done[len(nov_rows):]),
        "classification_summary": summarize_classification(classification),
        "novelty": novelty,
        "novelty_summary": summarize_novelty(novelty),
    }
    if generation is not None:
        results["generation"] = generation
        results["generation_summary"] = summarize_leave_type_out(generation)
    results["early_summary"] = summarize_early(results["early"])
    results["summary"] = _summary(results["classification_summary"],
                                  results["novelty_summary"])
    results["settings"] = pd.Series({
        "data": source if description is None else str(description),
        "paper_preset": paper,
        "n_repeats": len(splits), "train_size": train_size,
        "n_test": len(splits[0][1]),
        "random_state": random_state if isinstance(random_state, Integral)
        else repr(random_state),
    })
    if out is not None:
        _write(results, X, y, error_types, Path(out), data, random_state)
    return results


def _generation_task(data, random_state):
    """Every error type's correction generated from the other types' by
    the default generator (:func:`skpih.generation.evaluate_leave_type_out`;
    its baselines are measured by ``benchmarks/generation.py``), in a
    list."""
    from ..generation import StrategyGenerator, evaluate_leave_type_out

    seed = random_state if isinstance(random_state, Integral) else 0
    return [evaluate_leave_type_out(
        data, generators={"default": StrategyGenerator(random_state=seed)})]


def generation_tasks(data, random_state):
    """The generation task of simulated data of three error types or more
    (a Bunch of the simulator, whose set-up gives the hole's geometry for
    the geometric check), or none."""
    peg_length = getattr(getattr(data, "preset", None), "peg_length", None)
    if peg_length is None or not hasattr(data, "target"):
        return []
    n_types = len(np.unique(data.target))
    if n_types < 3:  # one held out, two at least to learn from
        return []
    return [(_generation_task, (data, random_state), n_types)]


def _models_the_paper(data, preset):
    """Whether ``data`` are the embedded data of the ``paper`` preset (the
    only ones the paper's single-split accuracies can stand beside)."""
    if data is None:
        return preset in (None, "paper")
    return getattr(getattr(data, "preset", None), "name", None) == "paper"


#: The files :func:`reproduce` writes to ``out`` (replaced as one set).
OUTPUT_FILES = ("results.csv", "results.md", "classification_runs.csv",
                "novelty_runs.csv", "early_runs.csv", "generation_runs.csv",
                "figure2.png", "novelty_calibration.png", "early.png",
                "generation.png")
#: The files of the generation experiment, run on simulated data only.
GENERATION_FILES = ("generation_runs.csv", "generation.png")


def written_files(results):
    """The names of :data:`OUTPUT_FILES` that :func:`reproduce` writes for
    ``results``: the generation files only with a generation table."""
    return [name for name in OUTPUT_FILES
            if "generation" in results or name not in GENERATION_FILES]


def _generation_figure(data, error_types, random_state):
    """A held-out type's correction generated from the other types', drawn
    against the type's real corrections: the type of the paper's Figure 2
    (or the first), fitted and generated as the evaluation does."""
    from ..generation import StrategyGenerator
    from ..plotting import _figure2_label, plot_generated_correction
    from ..quaternion import markley_mean

    y = np.asarray(data.target)
    label = _figure2_label(y, error_types)
    held = y == label
    seed = random_state if isinstance(random_state, Integral) else 0
    generator = StrategyGenerator(random_state=seed).fit(
        [x for x, h in zip(data.data, held) if not h], y[~held])
    real = [x for x, h in zip(data.data, held) if h]
    starts = np.array([x[0] for x in real])
    start = np.concatenate([starts[:, :3].mean(axis=0),
                            markley_mean(starts[:, 3:])])
    trajectory, times, std = generator.generate(start, return_std=True)
    return plot_generated_correction(
        real, trajectory, times, std, sampling_rate=generator.sampling_rate,
        title=f"{label}: generated from the other {len(np.unique(y)) - 1} "
              "types' corrections")


def _write(results, X, y, error_types, out, data=None, random_state=0):
    """Write the result files of :func:`reproduce` to ``out``, each
    replacing its old file whole (:func:`~skpih._utils.files.replace_files`)."""
    import matplotlib.pyplot as plt

    from ..plotting import (
        plot_early_recognition,
        plot_figure2,
        plot_novelty_calibration,
    )

    def table(name):
        return lambda handle: results[name].to_csv(handle, index=False)

    def figure(draw):
        def write(handle):
            drawn = draw()
            try:
                drawn.savefig(handle, dpi=120, format="png")
            finally:
                plt.close(drawn)
        return write

    replace_files(out, [
        ("results.csv", table("summary"), False),
        ("results.md", lambda handle: handle.write(format_markdown(results)), False),
        ("classification_runs.csv", table("classification"), False),
        ("novelty_runs.csv", table("novelty"), False),
        ("early_runs.csv", table("early"), False),
        ("figure2.png", figure(lambda: plot_figure2((X, y), error_types=error_types)),
         True),
        ("novelty_calibration.png",
         figure(lambda: plot_novelty_calibration(results["novelty"])), True),
        ("early.png", figure(lambda: plot_early_recognition(results["early"])), True),
    ] + ([
        ("generation_runs.csv", table("generation"), False),
        ("generation.png", figure(lambda: _generation_figure(
            data, error_types, random_state)), True),
    ] if "generation" in results else []))
    if "generation" not in results:  # none from another data set stays beside
        for name in GENERATION_FILES:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(out / name)
