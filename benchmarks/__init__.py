"""skpih benchmark suite: skpih and its peers timed side by side (see README.md)."""
