# Time cluster::clusGap on the points of a CSV file (columns x, y), as bench_gap_vs_r.py calls it:
#   Rscript benchmarks/r/clusgap_timing.R POINTS.csv K_MAX B NSTART
# Prints one line: seconds (elapsed, clusGap alone, R startup excluded).
suppressPackageStartupMessages(library(cluster))
args <- commandArgs(trailingOnly = TRUE)
x <- as.matrix(read.csv(args[1]))
k_max <- as.integer(args[2]); B <- as.integer(args[3]); nstart <- as.integer(args[4])
set.seed(1)
t <- system.time(
  clusGap(x, FUNcluster = kmeans, K.max = k_max, B = B, d.power = 2,
          spaceH0 = "scaledPCA", nstart = nstart, verbose = FALSE)
)
cat(sprintf("%.3f\n", t[["elapsed"]]))
