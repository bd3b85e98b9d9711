"""Cluster analysis of pass locations: k-means and the gap statistic (paper section 2.2.1)."""

from papa_analysis.clustering.gap import RULES, choose_k, gap_statistic, max_se
from papa_analysis.clustering.kmeans import KMeansFit, kmeans
from papa_analysis.clustering.passes import (
    PassClusters,
    figure4_data,
    mean_pass_location,
    pass_location_clusters,
)

__all__ = [
    "RULES",
    "KMeansFit",
    "PassClusters",
    "choose_k",
    "figure4_data",
    "gap_statistic",
    "kmeans",
    "max_se",
    "mean_pass_location",
    "pass_location_clusters",
]
