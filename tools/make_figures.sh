#!/usr/bin/env bash
# The figure sets of the three full-size studies in docs/figures/<case>/ (PP) and, for inflow
# and proximal-distal, docs/figures/<case>/rm/ (RM): SVG, with an index README.md each, as
# linked from the README's "Figures" section and docs/paper_comparison.md.
#
#   tools/make_figures.sh [STUDIES] [PULSESCOPE]
#
# STUDIES (default: studies) holds or receives the study directories inflow (351 runs,
# level 5), proximal (769 runs, level 5) and proximal-distal (545 runs, level 4): each is run
# to its case's default level, or resumed, or left alone when finished (`pulsescope study` is
# idempotent). About 10 min each on 2 idle cores; THREADS=1 nice tools/make_figures.sh on a busy
# machine. Then `pulsescope figures` writes each set (well under a second each), the group
# figure comparing the three cases side by side.
set -euo pipefail
studies=${1:-studies}
ps=${2:-target/release/pulsescope}
threads=${THREADS:-}
cases=(inflow proximal proximal-distal)
for c in "${cases[@]}"; do
  "$ps" study --case "$c" --out "$studies/$c" --quiet ${threads:+--threads "$threads"}
done
for c in "${cases[@]}"; do
  others=()
  for o in "${cases[@]}"; do [ "$o" = "$c" ] || others+=("$studies/$o"); done
  compare=$(IFS=,; echo "${others[*]}")
  rm -rf "docs/figures/$c"
  "$ps" figures "$studies/$c" --out "docs/figures/$c" --format svg --compare "$compare"
  # RM: the paper's RM findings are about the inflow and proximal-distal cases (and the sets
  # stay under 5 MB in all).
  if [ "$c" != proximal ]; then
    "$ps" figures "$studies/$c" --out "docs/figures/$c/rm" --format svg --qoi rm --compare "$compare"
  fi
done
du -sh docs/figures
