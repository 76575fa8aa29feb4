#!/usr/bin/env bash
# Every study docs/paper_comparison.md uses, then the document itself: for each shipped network
# (network55, network55-paper-beta) the paper's three studies at full size:
#
#   ref  inflow           level 5,  351 runs
#   C1   proximal         level 5,  769 runs
#   C2   proximal-distal  level 5, 2561 runs (its level 4, 545 runs, is the paper's design;
#                                   level 5 scores F6)
#
#   tools/variant_studies.sh DIR [PULSESCOPE]
#
# Stores go to DIR/NETWORK/{inflow,proximal,proximal-distal} (keep them out of the
# repository); a study already complete is resumed in no time. Then the document is written
# from them with the hand-written notes checked against its tables:
#
#   cargo run --release --example paper_comparison -- document --studies DIR \
#       --network network55 --network network55-paper-beta \
#       --notes docs/paper_comparison_notes.md > docs/paper_comparison.md
#
# The six studies took 4 min of wall time on 2 cores (2026-12-24; network55: 9, 16 and 53 s,
# network55-paper-beta: 9, 21 and 117 s while a build shared the cores; the document's study
# table has each store's wall time and size).
set -euo pipefail
dir=${1:?usage: tools/variant_studies.sh DIR [PULSESCOPE]}
ps=${2:-target/release/pulsescope}
networks=(network55 network55-paper-beta)
for net in "${networks[@]}"; do
  mkdir -p "$dir/$net"
  "$ps" study --case inflow --level 5 --network "$net" --out "$dir/$net/inflow" --quiet
  "$ps" study --case proximal --level 5 --network "$net" --out "$dir/$net/proximal" --quiet
  "$ps" study --case proximal-distal --level 5 --network "$net" --out "$dir/$net/proximal-distal" --quiet
done
args=()
for net in "${networks[@]}"; do args+=(--network "$net"); done
cargo run --release --example paper_comparison -- document --studies "$dir" "${args[@]}" \
  --notes docs/paper_comparison_notes.md > docs/paper_comparison.md.new
mv docs/paper_comparison.md.new docs/paper_comparison.md
