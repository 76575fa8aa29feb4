#!/usr/bin/env bash
# The level-4 variant studies behind the variant tables of docs/paper_comparison.md, and the
# default network's full-size studies (levels 5; proximal-distal to level 5 = 2561 runs).
#
#   tools/variant_studies.sh DIR [PULSESCOPE]
#
# Writes the variant network presets (tools/gen_presets.py --variants: the table's beta `t-*`
# and the paper's formula `p-*`, peripheral compliance, R1 at the operating pressure, venous
# pressure, Stevens exponent; `t-c0.25` and `p-c0.5` are byte-identical to the built-in
# network55 and network55-paper-beta) and case files (the built-in cases with `network` pointing
# at a variant and, for `pd-s10*`, another sigma profile) into DIR, then runs the studies
# one after the other on all cores. About 2 h on 2 cores. Then:
#
#   cargo run --release --example paper_comparison -- DIR/full --variants DIR/studies \
#       > docs/paper_comparison.md
set -euo pipefail
dir=${1:?usage: tools/variant_studies.sh DIR [PULSESCOPE]}
ps=${2:-target/release/pulsescope}
mkdir -p "$dir/nets" "$dir/cases" "$dir/studies" "$dir/full"
python3 tools/gen_presets.py --variants "$dir/nets"
dir=$(cd "$dir" && pwd)
case_file() { # variant case-preset tag sigma0 sigma1
  sed -e "s#^network = .*#network = \"$dir/nets/$1.toml\"#" \
      -e "s#^sigma_start_percent = .*#sigma_start_percent = $4#" \
      -e "s#^sigma_end_percent = .*#sigma_end_percent = $5#" \
      "presets/cases/$2.toml" > "$dir/cases/$1-$3.toml"
}
for n in "$dir"/nets/*.toml; do
  v=$(basename "$n" .toml)
  case_file "$v" inflow inflow 15.0 5.0
  case_file "$v" proximal prox 15.0 5.0
  case_file "$v" proximal-distal pd 15.0 5.0
  case_file "$v" proximal-distal pd-s10 10.0 10.0
  case_file "$v" proximal-distal pd-s10to5 10.0 5.0
done
run() { "$ps" study --case "$dir/cases/$1.toml" --level "$2" --out "$dir/studies/$1" --quiet; }
# The default network's full-size studies (their level-4 subsets are the p-c0.5 columns).
run p-c0.5-inflow 5
run p-c0.5-prox 5
run p-c0.5-pd 5
for s in p-c0.5-inflow p-c0.5-prox p-c0.5-pd; do
  ln -sfn "$dir/studies/$s" "$dir/full/$(echo "$s" | sed 's/p-c0.5-//; s/^prox$/proximal/; s/^pd$/proximal-distal/')"
done
for v in t-c0.25 t-c0.75 t-c1.5 p-c0.25 p-c0.75 p-c1.5 t-r1op p-r1op t-pv10 p-pv10 t-n9 p-n9 t-n17 p-n17; do
  run "$v-inflow" 4
done
for v in t-c0.25-pd p-c0.5-pd-s10 p-c0.5-pd-s10to5 t-c0.25-pd-s10 t-c0.25-pd-s10to5 p-c1.5-pd; do
  run "$v" 4
done
