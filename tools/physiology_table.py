#!/usr/bin/env python3
"""The operating summary of networks as one Markdown table.

    python3 tools/physiology_table.py PULSESCOPE PRESET...

Runs `PULSESCOPE run --preset PRESET --format json` for every PRESET (a built-in name or a
TOML file) at its nominal inflow and tabulates the `physiology` rows the run prints (computed
by `analysis::physiology`, see its module docs for the definitions): root PP, root diameter at
the mean pressure, carotid-femoral PWV foot to foot (and the linear-wave value at the mean
pressure), total arterial compliance (1D + peripheral), root characteristic impedance, root
mean pressure and the mean effective terminal reflection coefficient; a value outside its
adult range is marked (low) or (high). The ranges and their sources follow the table.

Used for presets/README.md (every built-in network) and by tools/tube_law_scan.sh (the 19
readings of the tube-law scan).
"""
import json
import os
import subprocess
import sys

COLUMNS = [
    ("root_pp_mmhg", "root PP mmHg"),
    ("root_diameter_cm", "root diameter cm"),
    ("cf_pwv_m_s", "cf-PWV m/s"),
    ("cf_pwv_linear_m_s", "cf-PWV linear m/s"),
    ("compliance_total_ml_per_mmhg", "compliance ml/mmHg"),
    ("root_impedance_mmhg_s_per_ml", "root Z mmHg s/ml"),
    ("mean_pressure_mmhg", "mean p mmHg"),
    ("effective_rt_mean", "mean Rt_eff"),
]
DIGITS = {"root_pp_mmhg": 1, "root_diameter_cm": 2, "cf_pwv_m_s": 2, "cf_pwv_linear_m_s": 2,
          "compliance_total_ml_per_mmhg": 2, "root_impedance_mmhg_s_per_ml": 4,
          "mean_pressure_mmhg": 1, "effective_rt_mean": 3}
MARK = {"adult": "", "below": " (low)", "above": " (high)"}


def run(ps, preset):
    out = subprocess.run([ps, "run", "--preset", preset, "--format", "json"],
                         capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit("%s run --preset %s failed: %s" % (ps, preset, out.stderr.strip()))
    return json.loads(out.stdout)


def cell(row):
    if row["value"] is None:
        return "n/a"
    text = "%.*f" % (DIGITS[row["key"]], row["value"])
    return text + MARK.get(row["verdict"], "") if row["verdict"] else text


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    ps, presets = sys.argv[1], sys.argv[2:]
    results = [(p, run(ps, p)) for p in presets]
    head = ["network", "root"] + [c[1] for c in COLUMNS] + ["cycles"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    ranges = {}
    for preset, r in results:
        rows = {row["key"]: row for row in r["physiology"]}
        name = os.path.splitext(os.path.basename(preset))[0] if preset.endswith(".toml") else preset
        cells = [name, r["root"]] + [cell(rows[k]) for k, _ in COLUMNS]
        cells.append("%d%s" % (r["cycles"], "" if r["converged"] else " (cap)"))
        print("| " + " | ".join(cells) + " |")
        for k, label in COLUMNS:
            if rows[k]["adult"]:
                ranges[label] = (rows[k]["adult"], rows[k]["source"])
    print()
    for label, ((lo, hi), source) in ranges.items():
        print("- %s, adult %g-%g: %s" % (label, lo, hi, source))


if __name__ == "__main__":
    main()
