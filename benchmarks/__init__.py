"""skpih benchmark suite: skpih and its peers timed side by side (see README.md).

Nothing here imports numpy: ``run.py`` reads :data:`PINNED_THREADS` before it
pins them, and the pinning must come before numpy and numba are imported.
"""

#: The thread variables of numba, OpenMP (dtaidistance) and BLAS that
#: ``run.py`` sets to 1.
PINNED_THREADS = ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS",
                  "OPENBLAS_NUM_THREADS")
