"""Private helpers, one module per job (the lowest layer with
:mod:`skpih._kernels`; they import nothing of skpih but its exceptions and
kernels)."""
