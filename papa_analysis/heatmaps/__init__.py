"""Trajectory heat maps, signatures and exact earth mover's distances between them.

``trajectory_histogram`` counts recorded hand positions on a grid over the table (the paper's
Figures 5 and 8); ``signatures`` / ``dataset_signatures`` build one low-resolution histogram per
pair or actor and block; ``emd`` is the exact earth mover's distance between two histograms
(metres, unit masses); ``pairwise_emd`` and ``mean_emd_per_unit`` give the paper's pair-level
and individual-level similarity measures; ``plot_heatmap`` draws a histogram over the table.
"""

from papa_analysis.heatmaps._gridflow import EMDSolverError
from papa_analysis.heatmaps.emd import GROUNDS, emd
from papa_analysis.heatmaps.histogram import (
    GRIDS,
    HAND_POINTS,
    Histogram2D,
    grid_edges,
    grid_shape,
    trajectory_histogram,
)
from papa_analysis.heatmaps.pairwise import mean_emd_per_unit, pairwise_emd
from papa_analysis.heatmaps.plot import HeatmapPlot, Layout, draw_layout, plot_heatmap
from papa_analysis.heatmaps.signatures import (
    LEVELS,
    Signatures,
    dataset_signatures,
    signatures,
)
from papa_analysis.heatmaps.synthetic import synthetic_hand_positions, synthetic_histogram

__all__ = [
    "GRIDS",
    "GROUNDS",
    "HAND_POINTS",
    "LEVELS",
    "EMDSolverError",
    "HeatmapPlot",
    "Histogram2D",
    "Layout",
    "Signatures",
    "dataset_signatures",
    "draw_layout",
    "emd",
    "grid_edges",
    "grid_shape",
    "mean_emd_per_unit",
    "pairwise_emd",
    "plot_heatmap",
    "signatures",
    "synthetic_hand_positions",
    "synthetic_histogram",
    "trajectory_histogram",
]
