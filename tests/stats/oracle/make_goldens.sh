#!/usr/bin/env bash
# Regenerate the R reference values of tests/stats (needs R with BayesFactor; the tests
# themselves only read the committed CSV and .out.txt files, never R).
#   tests/stats/oracle/make_goldens.sh            # oracles in ../shared/oracles
#   ORACLES=/path/to/oracles tests/stats/oracle/make_goldens.sh
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$HERE/../../.." && pwd)"
ORACLES="${ORACLES:-$ROOT/../shared/oracles}"
cd "$HERE"

# R's PlantGrowth (weight by group ctrl/trt1/trt2, 10 each).
Rscript -e 'd <- PlantGrowth; write.csv(data.frame(group = d$group, value = d$weight),
  "plantgrowth.csv", row.names = FALSE)'

# Unbalanced sets: three groups; four groups; two groups; and four groups with a group of
# one (the oracle's Welch test rejects a group of one, so that set calls R directly).
Rscript -e 'set.seed(1); n <- c(a = 5, b = 8, c = 12); m <- c(0, 0.8, 0.3)
  g <- rep(names(n), n); v <- round(rnorm(sum(n), rep(m, n)), 3)
  write.csv(data.frame(group = g, value = v), "unbalanced3.csv", row.names = FALSE)'
Rscript -e 'set.seed(2); n <- c(w = 2, x = 6, y = 4, z = 9); m <- c(0, 0.2, -0.1, 0.1)
  g <- rep(names(n), n); v <- round(rnorm(sum(n), rep(m, n)), 3)
  write.csv(data.frame(group = g, value = v), "unbalanced4.csv", row.names = FALSE)'
Rscript -e 'set.seed(3); n <- c(p = 7, q = 11); m <- c(0, 1)
  g <- rep(names(n), n); v <- round(rnorm(sum(n), rep(m, n)), 3)
  write.csv(data.frame(group = g, value = v), "twogroups.csv", row.names = FALSE)'

Rscript -e 'set.seed(4); n <- c(s = 1, t = 5, u = 3, v = 6); m <- c(1, 0, 0.5, 0.2)
  g <- rep(names(n), n); v <- round(rnorm(sum(n), rep(m, n)), 3)
  write.csv(data.frame(group = g, value = v), "groupofone.csv", row.names = FALSE)'

for f in plantgrowth unbalanced3 unbalanced4 twogroups; do
  "$ORACLES/anovabf" "$f.csv" > "$f.out.txt"
done

Rscript -e 'suppressPackageStartupMessages(library(BayesFactor))
  d <- read.csv("groupofone.csv", colClasses = c("character", "numeric"))
  d$group <- factor(d$group, levels = unique(d$group)); set.seed(1)
  bf <- extractBF(anovaBF(value ~ group, data = d, rscaleFixed = "medium", progress = FALSE))
  s <- summary(aov(value ~ group, data = d))[[1]]
  tk <- TukeyHSD(aov(value ~ group, data = d))$group
  cat(sprintf("BF10=%.17g\nbf_error=%.6g\nF=%.17g\ndf1=%d\ndf2=%d\np=%.17g\n", bf$bf[1],
              bf$error[1], s[["F value"]][1], s[["Df"]][1], s[["Df"]][2], s[["Pr(>F)"]][1]))
  for (r in rownames(tk)) cat(sprintf("tukey[%s]_diff=%.17g\ntukey[%s]_p=%.17g\n", r,
                                      tk[r, "diff"], r, tk[r, "p adj"]))' > groupofone.out.txt

# The paper's Table 1 from F(2, 27) = 0.43 with n = 10 per group (BayesFactor's F route).
Rscript -e 'suppressPackageStartupMessages(library(BayesFactor))
  r <- oneWayAOV.Fstat(0.43, 10, 3, rscale = "medium")
  cat(sprintf("BF10=%.17g\nlogBF10=%.17g\nbf_error=%.6g\nbf_error_pct=%.6g\n",
              exp(r$bf), r$bf, r$properror, 100 * r$properror))
  cat(sprintf("R_version=%s.%s\nBayesFactor_version=%s\n", R.version$major, R.version$minor,
              as.character(packageVersion("BayesFactor"))))' > table1_fstat.out.txt
