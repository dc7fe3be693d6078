#!/usr/bin/env bash
# Regenerates docs/ACCURACY.md, docs/accuracy_pareto.png, docs/accuracy_study.json and the
# presets' figures (common/scene/accuracy_figures.json): the accuracy-cost study through a
# private granlabd. First run: ~1.5 h on 2 cores; its runs stay cached in var/accuracy-study,
# so a rerun that changes nothing takes a minute. Rebuild afterwards to compile the figures in.
#   bench/accuracy_study.sh [BUILD_DIR]
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$top/build}
cmake --build "$build" --target granlabd granlab
python3 "$top/bench/accuracy_study.py" "$build" --out "$top/docs"
python3 "$top/bench/accuracy_report.py" "$top/docs/accuracy_study.json"
