#!/usr/bin/env bash
# Regenerate every golden file of tests/decisions/data/ from Weka 3.6.14 (Debian package
# weka, installed by /work/shared/oracles/install.sh; needs java and jshell). The tests
# never run this script: they read its committed outputs.
#
#   tests/decisions/oracle/make_goldens.sh [PYTHON] [J48_ORACLE]
#
# 1. make_datasets.py: Weka's example ARFF files -> CSV (+ declared value orders), and the
#    generated datasets.
# 2. run_oracle.py: /work/shared/oracles/j48 on every case -> data/goldens/*.txt, index.csv.
# 3. weka_folds.jsh: Weka's cross-validation folds -> data/folds/*.csv.
# 4. java_random.jsh, number_formats.jsh: java.util.Random draws and Weka's number formats.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
data="$here/../data"
python="${1:-$here/../../../.venv/bin/python}"
oracle="${2:-/work/shared/oracles/j48}"
jar=/usr/share/java/weka.jar

"$python" "$here/make_datasets.py" "$data"
"$python" "$here/run_oracle.py" "$data" "$oracle"

mkdir -p "$data/folds"
for spec in iris:10:1 diabetes:5:7 credit-g:3:42; do
  IFS=: read -r name k seed <<<"$spec"
  jshell -R-Darff="/usr/share/doc/weka/examples/$name.arff" -R-Dfolds="$k" -R-Dseed="$seed" \
    --class-path "$jar" "$here/weka_folds.jsh" 2>/dev/null \
    | grep -E '^(test|train),' >"$data/folds/${name}__k${k}__s${seed}.csv"
done
jshell "$here/java_random.jsh" 2>/dev/null | grep -E '^(seed|-?[0-9])' >"$data/java_random.csv"
jshell --class-path "$jar" "$here/number_formats.jsh" 2>/dev/null \
  | grep -E '^(value|-?[0-9])' >"$data/number_formats.csv"
