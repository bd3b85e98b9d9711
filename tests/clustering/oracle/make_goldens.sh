#!/usr/bin/env bash
# Regenerate the R goldens of tests/clustering/test_gap.py (needs R with package cluster and
# the clusgap oracle; the tests themselves only read the files written here).
#   tests/clustering/oracle/make_goldens.sh [path/to/clusgap]
set -euo pipefail
cd "$(dirname "$0")"
CLUSGAP=${1:-/work/shared/oracles/clusgap}

# fixed point sets, rounded to 6 decimals so the CSV text is the exact input on both sides
Rscript --vanilla - <<'R'
set.seed(20190101)
r6 <- function(m) round(m, 6)
one <- data.frame(x = rnorm(40, 0.30, 0.04), y = rnorm(40, 0.62, 0.03))
three <- data.frame(x = c(rnorm(15, 0, 0.08), rnorm(15, 1, 0.08), rnorm(15, 0.5, 0.08)),
                    y = c(rnorm(15, 0, 0.08), rnorm(15, 0, 0.08), rnorm(15, 0.9, 0.08)))
d3 <- data.frame(a = c(rnorm(15, 0, 0.1), rnorm(15, 1, 0.1)),
                 b = c(rnorm(15, 0, 0.1), rnorm(15, 1, 0.1)),
                 c = rnorm(30, 0, 0.1))
tiny <- data.frame(x = c(0, 0.1, 0.05, 1, 1.1, 0.4), y = c(0, 0.02, 0.1, 0.5, 0.45, 0.9))
write.csv(r6(one), "one_blob.csv", row.names = FALSE)
write.csv(r6(three), "three_blobs.csv", row.names = FALSE)
write.csv(r6(d3), "two_blobs_3d.csv", row.names = FALSE)
write.csv(tiny, "tiny.csv", row.names = FALSE)

# maxSE on the vectors of clusGap's documentation example (and a few edge cases), every
# method and SE.factor
library(cluster)
cases <- list(
  doc = list(f = c(2, 3, 5, 4, 7, 8, 5, 4), s = c(1, 1, 2, 1, 1, 3, 1, 1) / 2),
  increasing = list(f = c(0.1, 0.2, 0.3), s = c(0.05, 0.05, 0.05)),
  single = list(f = 0.7, s = 0.1),
  ties = list(f = c(0.4, 0.4, 0.2), s = c(0, 0, 0)),
  within_se = list(f = c(0.50, 0.58, 0.55), s = c(0.1, 0.1, 0.1))
)
mets <- eval(formals(maxSE)$method)
rows <- list()
for (nm in names(cases)) for (SEf in c(0, 1/4, 1, 2, 4)) for (M in mets) {
  cs <- cases[[nm]]
  rows[[length(rows) + 1]] <- data.frame(case = nm, f = paste(cs$f, collapse = " "),
    se = paste(cs$s, collapse = " "), se_factor = SEf, method = M,
    k = maxSE(cs$f, cs$s, method = M, SE.factor = SEf))
}
write.csv(do.call(rbind, rows), "maxse_goldens.csv", row.names = FALSE)
cat(R.version.string, "; cluster", format(packageVersion("cluster")), "\n",
    file = "R_VERSION.txt", sep = "")
R

run() {  # run NAME FILE [clusgap options...]
  local name=$1 file=$2; shift 2
  "$CLUSGAP" "$file" "$@" > "$name.txt"
}
run one_blob_pca_d2      one_blob.csv     --B 500 --seed 1 --dpower 2
run one_blob_original_d2 one_blob.csv     --B 500 --seed 1 --dpower 2 --space original
run one_blob_pca_d1      one_blob.csv     --B 500 --seed 1 --dpower 1
run three_blobs_pca_d2   three_blobs.csv  --B 500 --seed 1 --dpower 2
run three_blobs_original_d2 three_blobs.csv --B 500 --seed 1 --dpower 2 --space original
run two_blobs_3d_pca_d2  two_blobs_3d.csv --B 500 --seed 1 --dpower 2 --kmax 4
run tiny_pca_d2          tiny.csv         --B 500 --seed 1 --dpower 2
