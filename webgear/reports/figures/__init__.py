"""Figures, one module per topic (bearing, mesh, dynamics ...); each function takes computed
results and a path and writes a PNG. Physics never draws."""
