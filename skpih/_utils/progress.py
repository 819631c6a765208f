"""Progress bars (private): one tqdm factory for every long loop."""

import sys


def progress_bar(total, desc, unit, enabled=True):
    """A tqdm bar on stderr over ``total`` steps, or None when ``enabled``
    is false or there is nothing to do."""
    if not enabled or total == 0:
        return None
    from tqdm.auto import tqdm

    return tqdm(total=total, file=sys.stderr, unit=unit, desc=desc)
