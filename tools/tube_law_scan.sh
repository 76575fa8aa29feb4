#!/usr/bin/env bash
# The tube-law reading scan of issue 19 (README "Which network"): 19 readings of the 55-artery
# table, each run through the three built-in cases at level 4, and their physiology table.
#
#   tools/tube_law_scan.sh DIR [PULSESCOPE] [all|studies|table|score]
#
# Readings (tools/gen_presets.py --tube-law-scan DIR/nets, which prints their derived numbers):
# - beta{1,1.25,1.53,2,2.66}-pext{0,80,95}: beta = K x the table's beta on every artery, the
#   tube law reaching A0 at p_ext = 0, 80 or 95 mmHg (p_ext_pa on every artery), outlets by the
#   built-in rule recalibrated to a 95 mmHg nominal mean, peripheral compliance 0.5 ml/mmHg in
#   every reading (why: the comment above SCAN_BETA in tools/gen_presets.py);
# - network55-c0.25: the default network55 as it was when the scan was run (peripheral
#   compliance 0.25 ml/mmHg; today's network55 is beta1-pext0, the rule's choice);
#   network55-paper-beta: byte-identical to the built-in network;
# - network55-c0.25-rt, network55-paper-beta-rt: those two with every terminal's effective
#   reflection coefficient (R1 + R2 - Z_op)/(R1 + R2 + Z_op) held at the table's Rt, the venous
#   pressure keeping the 95 mmHg nominal mean.
# Case files DIR/cases/<reading>-{inflow,prox,pd}.toml are the built-in cases with `network`
# pointing at the reading; the studies (inflow, proximal and proximal-distal at level 4:
# 111 + 209 + 545 = 865 runs, 16 435 for the scan) go to DIR/studies/<reading>-{inflow,prox,pd},
# one after the other on all cores; DIR/scan.log has each study's start, end and summary. A
# killed scan resumes where it stopped when the same command is run again (every study resumes
# from its record file; a finished one only prints its summary). Measured: 2 h 33 min on 2
# cores shared with other work (nice -n 10), 57 stores of 7.9 / 14.8 / 38.7 MB, 1.1 GB in all.
#
# `table` (also the last step of `all`) runs every reading once at the nominal inflow and
# writes its operating summary (tools/physiology_table.py: root PP, ascending-aorta diameter,
# cf-PWV, total compliance, root impedance, mean pressure, mean effective reflection
# coefficient) to DIR/physiology.md and stdout. `score` (also the last step of `all`) scores
# each reading's three studies by the paper's pre-registered findings (examples/paper_comparison
# `score`) into DIR/scores/<reading>.json. The document is then
#
#   python3 tools/scan_table.py DIR --full NAME=SCORE.json ... > docs/tube_law_scan.md
#
# with the full-size scores of the best readings (their studies: tools/variant_studies.sh).
set -euo pipefail
dir=${1:?usage: tools/tube_law_scan.sh DIR [PULSESCOPE] [all|studies|table]}
ps=${2:-target/release/pulsescope}
what=${3:-all}
case $what in all|studies|table|score) ;; *) echo "third argument: all, studies, table or score, not $what" >&2; exit 2;; esac
mkdir -p "$dir/nets" "$dir/cases" "$dir/studies"
python3 tools/gen_presets.py --tube-law-scan "$dir/nets" > "$dir/nets/derived.txt"
dir=$(cd "$dir" && pwd)
readings=$(sed -n '2,$s/ .*//p' "$dir/nets/derived.txt")
for r in $readings; do
  for c in inflow:inflow proximal:prox proximal-distal:pd; do
    sed -e "s#^network = .*#network = \"$dir/nets/$r.toml\"#" \
        "presets/cases/${c%%:*}.toml" > "$dir/cases/$r-${c##*:}.toml"
  done
done
if [ "$what" = all ] || [ "$what" = studies ]; then
  for r in $readings; do
    for c in inflow prox pd; do
      echo "$(date -u +%FT%TZ) start $r-$c" >> "$dir/scan.log"
      "$ps" study --case "$dir/cases/$r-$c.toml" --level 4 --out "$dir/studies/$r-$c" --quiet \
        >> "$dir/scan.log" 2>&1 || echo "$(date -u +%FT%TZ) FAILED $r-$c (status $?)" >> "$dir/scan.log"
      echo "$(date -u +%FT%TZ) end $r-$c" >> "$dir/scan.log"
    done
  done
fi
if [ "$what" = all ] || [ "$what" = table ]; then
  nets=()
  for r in $readings; do nets+=("$dir/nets/$r.toml"); done
  python3 tools/physiology_table.py "$ps" "${nets[@]}" | tee "$dir/physiology.md"
fi
if [ "$what" = all ] || [ "$what" = score ]; then
  mkdir -p "$dir/scores"
  cargo build --release --example paper_comparison --quiet
  for r in $readings; do
    target/release/examples/paper_comparison score --ref "$dir/studies/$r-inflow" \
      --c1 "$dir/studies/$r-prox" --c2 "$dir/studies/$r-pd" > "$dir/scores/$r.json" \
      || echo "$r: not scored (status $?)" >&2
  done
fi
