"""Novelty detection of the prototype classifiers (private): the label of
novel queries and the per-class thresholds."""

import numpy as np

from ._state import is_string_labels


def resolve_novelty_label(novelty_threshold, novelty_label, labels):
    """The label predicted for novel queries (None: novelty detection off)."""
    if novelty_threshold is None:
        return None
    label = novelty_label
    if label is None:
        label = "novel" if is_string_labels(labels) else -1
    if any(bool(label == c) for c in labels):
        raise ValueError(
            f"novelty_label={label!r} is one of the known classes; choose "
            "a label that no class uses."
        )
    return label


def class_thresholds(novelty_threshold, quantile, margin, labels, states):
    """One novelty threshold per class (``labels`` order), or None.

    A float: that value for every class. ``"auto"``: the ``quantile`` of a
    class's leave-one-out distances times ``margin``; a class without them
    (one demonstration) gets the median of the others.
    """
    if novelty_threshold is None:
        return None
    if novelty_threshold != "auto":
        return np.full(labels.size, float(novelty_threshold))
    out = np.full(labels.size, np.nan)
    for c, label in enumerate(labels):
        loo = states[label].loo
        if loo is not None:
            out[c] = np.quantile(loo, quantile) * margin
    learned = out[~np.isnan(out)]
    if learned.size == 0:
        raise ValueError(
            "novelty_threshold='auto' learns thresholds from leave-one-out "
            "distances and needs a class with two or more demonstrations; "
            "every class has one. Pass a float novelty_threshold instead."
        )
    out[np.isnan(out)] = np.median(learned)
    return out
