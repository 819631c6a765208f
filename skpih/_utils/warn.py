"""Warnings attributed to the user's line (private)."""

import inspect
import warnings
from pathlib import Path

import sklearn

# skpih and scikit-learn (whose wrappers call skpih's estimators)
_INTERNAL = (str(Path(__file__).resolve().parents[1]),
             str(Path(sklearn.__file__).resolve().parent))


def warn(message, category):
    """``warnings.warn`` at the first caller outside skpih and scikit-learn
    (their wrappers included), whatever path led here."""
    frame, level = inspect.currentframe().f_back, 2
    while frame is not None and frame.f_code.co_filename.startswith(_INTERNAL):
        frame, level = frame.f_back, level + 1
    warnings.warn(message, category, stacklevel=level)
