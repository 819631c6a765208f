"""skpih: learning robot exception strategies from demonstrated trajectories."""

__version__ = "0.1.0"
