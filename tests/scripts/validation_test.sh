#!/usr/bin/env bash
# Validation against published and predecessor figures (issue 11): scripts/dm_report (the DM knee
# against the telemetric TKA and its fluoroscopy, engine/MODEL.md section 9) and
# scripts/validation_report (the design responses of studies/design_responses.toml). The bands
# are those the two scripts state in their headers. Each check is listed below as expected to
# pass, or as a known disagreement with the reason (engine/MODEL.md section 9, "What still
# disagrees"): the test fails when a passing check fails and when a known disagreement starts to
# pass (then move it to the passing list). Arguments: the tkasim binary, a scratch folder.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
tkasim="$1"
work="$2"
mkdir -p "$work"
"$repo/scripts/dm_report" --tkasim "$tkasim" -o "$work/dm_cr.h5" > "$work/dm_report.txt"
"$repo/scripts/validation_report" --tkasim "$tkasim" -o "$work/design_responses.h5" \
  > "$work/validation_report.txt"
"$repo/scripts/dm_report" --passive --tkasim "$tkasim" -o "$work/dm_passive_flexion.h5" \
  > "$work/dm_passive_report.txt"
cat "$work/dm_report.txt" "$work/validation_report.txt" "$work/dm_passive_report.txt"

/usr/bin/python3 - "$work/dm_cr_report.csv" "$work/design_responses_report.csv" \
  "$work/dm_passive_flexion_report.csv" <<'PY'
import csv
import sys

PASS = {
    # DM: peak forces (telemetric TKA, +-20 %) and the patellofemoral range
    "peak_tf_total_bw", "peak_tf_medial_bw", "peak_pf_bw",
    # design responses
    "ps_rollback_medial_mm", "ps_rollback_lateral_mm", "groove_pf_peak_falls",
    "as_lateral_minus_medial_mm",
}
KNOWN = {
    "peak_tf_total_flexion_deg": "the force rises to the end of the bend (122 deg): after the "
        "ankle's dorsiflexion limit the knee moment stays, the patellar tendon's lever falls",
    "peak_tf_medial_flexion_deg": "as the total peak (118 deg)",
    "peak_tf_lateral_flexion_deg": "as the total peak: at the end of the bend (122.02 deg, "
        "the band ends at 122)",
    "peak_tf_lateral_bw": "1.67 xBW, just under the band's 1.68: the Hill hamstrings (49.6 N at "
        "5 deg falling to 9.3 N) unload the knee (constant 100 N: 1.75)",
    "medial_ap_42deg_mm": "DM's dish and patellar tendon hold the condyles: AP stiffness 67 N/mm "
        "at 42 deg; -8.5 mm needs ~540 N more posterior drive than any element gives (not a "
        "frame offset: the tray's frame differs from T by < 0.6 mm; 0.5 mm off at 5 deg)",
    "medial_ap_max_flexion_mm": "anterior slide in deep flexion (gravity shear on the leaning "
        "tibia, hamstrings, slack PCL at dm.osim's slack lengths)",
    "medial_ap_change_mm": "as above",
    "lateral_ap_42deg_mm": "as the medial (-2.7 mm with the tibia's coupled rotation)",
    "lateral_ap_max_flexion_mm": "as the medial",
    "lateral_ap_change_mm": "as the medial",
    "ps_external_rotation_deg": "7.6 deg: the tibia's internal rotation with dorsiflexion "
        "(8 deg at the ankle limit) against a hip spring 20x stiffer in rotation than the knee "
        "(with activity.tibia_axial = free: 5.7 deg)",
    "groove_rotation_monotone": "the patella follows the groove laterally and the patellar "
        "tendon turns the femur internally (-0.1 deg): the inferior rotation shifts the groove "
        "laterally where the patella runs (the generator turns it about the groove's "
        "superior/inferior junction; free tibia: -0.5 deg)",
    "groove_rotation_gain_deg": "as above",
    "groove_tf_peak_falls": "unchanged within 0.3 %",
    "as_rotation_monotone": "the centred post pushes both condyles forward alike (+5.2, +5.3 mm)",
    "as_internal_rotation_gain_deg": "as above (0.14 deg)",
}
# DM's passive flexion against OpenSim-JAM's (scripts/dm_report --passive), at JAM's rate
# (baseline) and 4x slower (c0000)
# With dm.osim's Hill hamstrings (27.8 N at 0 deg falling to 8.6 N at 90 deg) the lateral condyle
# rolls back as JAM's; the medial does not, so the femur turns externally.
MEDIAL_WHY = ("no medial rollback: with the Hill hamstrings (8.6 N at 90 deg) the lateral condyle "
              "rolls back as JAM's, the medial stays forward; what holds it there is open "
              "(engine/MODEL.md section 9)")
for case in ("baseline", "c0000"):
    PASS |= {f"passive_{case}_axial_rotation_change_40deg_deg",
             f"passive_{case}_lateral_ap_change_90deg_mm"}
    KNOWN[f"passive_{case}_axial_rotation_change_90deg_deg"] = (
        "the femur turns externally (10.0 deg at 90 deg, JAM 1.6): the lateral condyle rolls back, "
        "the medial does not")
    for a in (40, 90):
        KNOWN[f"passive_{case}_medial_ap_change_{a}deg_mm"] = MEDIAL_WHY
PASS.add("passive_c0000_lateral_ap_change_40deg_mm")  # -0.0 mm (JAM -1.7)
KNOWN["passive_baseline_lateral_ap_change_40deg_mm"] = (
    "+0.4 mm at JAM's rate (JAM -1.7; 4x slower: -0.0, a pass): the band's edge")
failures = []
seen = set()
for path in sys.argv[1:]:
    with open(path) as fh:
        for row in csv.DictReader(fh):
            key, result = row["key"], row["result"]
            if result == "info":
                continue
            seen.add(key)
            if key in PASS and result != "pass":
                failures.append(f"{key}: {row['simulated']} is outside {row['low']} .. {row['high']}")
            elif key in KNOWN and result == "pass":
                failures.append(f"{key}: now passes ({row['simulated']}): move it to PASS")
            elif key not in PASS and key not in KNOWN:
                failures.append(f"{key}: not listed in this test")
missing = (PASS | set(KNOWN)) - seen
failures += [f"{k}: not in the reports" for k in sorted(missing)]
for k, why in KNOWN.items():
    print(f"known disagreement {k}: {why}")
if failures:
    print("validation FAILED:\n  " + "\n  ".join(failures))
    sys.exit(1)
print(f"validation: {len(PASS)} checks pass, {len(KNOWN)} known disagreements unchanged")
PY
