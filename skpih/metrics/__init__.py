"""Distances between trajectories: the DTW family."""
