"""What the fork server of ``skpih reproduce`` imports before it forks a
worker (private; :data:`._workers.PRELOAD`).

The experiments' modules (and with them skpih's estimators, scikit-learn,
scipy, pandas), then the machine code of the server's share of the kernels
(:data:`skpih._kernels.warmup.SHARES`), compiled or loaded from numba's
cache: every worker forked afterwards has it in memory, and loads the share
of the command's process from the cache, where that process has put it
meanwhile (``_workers.run``). On the first run after installation this
compiles the kernels once, in two processes, instead of in every worker.

It does all this only in a fork server started by
``_workers.fork_server_workers`` (:data:`._workers.SERVER_FLAG` in its
environment): imported anywhere else, it does nothing.
"""

import os
import signal

from ._workers import SERVER_FLAG

if os.environ.get(SERVER_FLAG) == "1":  # a server of fork_server_workers
    # The server ignores interrupts once it has imported this list (Ctrl-C
    # goes to the whole process group; the command stops the workers): from
    # the start, so that an interrupt during the compilation prints no
    # traceback.
    signal.signal(signal.SIGINT, signal.SIG_IGN)

    from .._kernels.warmup import SHARES, compile_entry_points
    from . import _report  # noqa: F401 - and the modules of the tasks

    try:
        compile_entry_points(SHARES[0])
    except Exception:  # noqa: BLE001 - a worker compiles what it calls, and
        pass  # reports a real error there; the server must not die of it
