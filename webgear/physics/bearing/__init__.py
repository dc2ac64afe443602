"""Sliding bearings: finite-difference Reynolds journal bearing and squeeze-film thrust plates."""
