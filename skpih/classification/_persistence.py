"""Pickles of the prototype classifiers record the skpih version (private)."""

import warnings

from ..exceptions import InconsistentVersionWarning


class _VersionedPickle:
    """Record the skpih version in a pickle; warn when it loads under
    another one (:class:`~skpih.exceptions.InconsistentVersionWarning`), as
    scikit-learn does for its own version (mixin, before ``BaseEstimator``).
    """

    def __getstate__(self):
        from .. import __version__

        state = super().__getstate__()
        state["_skpih_version"] = __version__
        return state

    def __setstate__(self, state):
        from .. import __version__

        state = dict(state)
        version = state.pop("_skpih_version", None)
        if version != __version__:
            warnings.warn(
                InconsistentVersionWarning(type(self).__name__, __version__, version)
            )
        super().__setstate__(state)
