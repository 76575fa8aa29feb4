#!/usr/bin/env bash
# The README's "adaptive versus isotropic" table, generated from real runs (never typed).
#
#   tools/adaptive_table.sh CONVDIR [WORKDIR]
#
# CONVDIR holds the deep isotropic studies of tools/convergence_studies.sh (studies/inflow,
# level 7; studies/proximal and studies/proximal-distal, level 6): the references, only read.
# The 10-input case has no such study: this runs presets/cases/limbs10.toml to level 4 (2 001
# runs, about 3 min at --threads 1; resumable) into WORKDIR/limbs10-l4 (default
# target/adaptive_table) and uses it as that case's reference. Then
# examples/adaptive_table.rs (the measure is in its docs) prints the table, which replaces the
# lines between the `adaptive-table` markers of README.md.
set -euo pipefail
conv=${1:?usage: tools/adaptive_table.sh CONVDIR [WORKDIR]}
work=${2:-target/adaptive_table}
cd "$(dirname "$0")/.."
cargo build --release --bin pulsescope --example adaptive_table
mkdir -p "$work"
nice -n 10 target/release/pulsescope study --case presets/cases/limbs10.toml --level 4 \
  --threads 1 --quiet --out "$work/limbs10-l4" > "$work/limbs10-l4.log" 2>&1
nice -n 10 target/release/examples/adaptive_table \
  "inflow=$conv/studies/inflow" "proximal=$conv/studies/proximal" \
  "proximal-distal=$conv/studies/proximal-distal" "limbs10=$work/limbs10-l4" > "$work/table.md"
awk -v table="$work/table.md" '
  /<!-- adaptive-table:begin -->/ { print; while ((getline line < table) > 0) print line; skip = 1; next }
  /<!-- adaptive-table:end -->/ { skip = 0 }
  !skip { print }
' README.md > "$work/README.md"
mv "$work/README.md" README.md
echo "README.md: table from $work/table.md"
