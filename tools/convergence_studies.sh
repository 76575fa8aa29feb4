#!/usr/bin/env bash
# The convergence studies of issue 19 §1 on the default network (network55): inflow to level 7
# (2 815 runs), proximal to level 6 (2 561 runs), proximal-distal to level 6 (10 625 runs).
#
#   tools/convergence_studies.sh DIR [PULSESCOPE] [THREADS]
#
# The built-in cases allow levels up to grid.max_level (6, 5, 5); this writes copies of them
# into DIR/cases with only max_level raised (so their case hash differs from the built-in ones,
# and their stores are refused for the built-in case), then runs the studies one after the
# other (default 2 threads), each resumable: run the same command again after an interruption.
# The wall time and the store size of each study are appended to DIR/timings.txt. Then:
#
#   cargo run --release --example convergence_table -- --timings DIR/timings.txt \
#       DIR/studies/inflow DIR/studies/proximal DIR/studies/proximal-distal \
#       > docs/convergence_tables.md
#   tools/rm_kinks.sh DIR/studies/proximal-distal > docs/rm_kinks.md
#
# The first prints, per case x quantity x level, the worst hold-out error, the largest index
# change, the verdict, and the PCE orders 2..6 each level's grid integrates exactly; the
# second the RM kink scans and the smooth reading's gain. Measured (2 threads, nice 10, a
# machine shared with other builds) on 2026-12-24, network55 at 0.5 ml/mmHg: proximal-distal
# 1 905 s and 781 MB, proximal 451 s and 188 MB, inflow 520 s and 206 MB (before, 0.25 ml/mmHg
# and the solver of issue 10: 7 492 s and 758 MB, 832 s and 182 MB, 565 s and 200 MB).
set -euo pipefail
dir=${1:?usage: tools/convergence_studies.sh DIR [PULSESCOPE] [THREADS]}
ps=${2:-target/release/pulsescope}
threads=${3:-2}
mkdir -p "$dir/cases" "$dir/studies"
case_file() { # case max_level
  sed -e "s#^max_level = .*#max_level = $2#" "presets/cases/$1.toml" > "$dir/cases/$1.toml"
}
run() { # case level
  local t0 t1
  t0=$(date +%s)
  "$ps" study --case "$dir/cases/$1.toml" --level "$2" --out "$dir/studies/$1" \
    --threads "$threads" --quiet
  t1=$(date +%s)
  printf '%s level %s: wall %s s, store %s bytes (%s)\n' "$1" "$2" "$((t1 - t0))" \
    "$(du -sb "$dir/studies/$1" | cut -f1)" "$(date -u +%FT%TZ)" >> "$dir/timings.txt"
}
case_file proximal-distal 6
case_file proximal 6
case_file inflow 7
run proximal-distal 6
run proximal 6
run inflow 7
