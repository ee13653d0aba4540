#!/usr/bin/env python3
"""Writes models/viva_female_arm.json and models/thums_v3_male_arm.json.

Inputs (all documented in models/README.md):
  - the paper's Tables 5 and 6 (F_max [kN], l_CEopt [mm], l_SEE0 [mm]), typed
    here from the paper and converted to SI;
  - path points, the triceps' wrapping cylinder and the forearm inertia from
    ../shared/data/holzbaur2005-elbow (Holzbaur et al. 2005 geometry via
    MoBL-ARMS, 50th-percentile male);
  - the path-length offsets, set by `ehtm calibrate` (lib/arm/calibration.h),
    so the build must exist (scripts/build.sh).

Frames: 'upper_arm' is the shared data's elbow-aligned humerus frame
upper_arm_E (origin at the elbow centre, z = flexion axis); 'forearm' is the
forearm frame (origin at the elbow centre, z = flexion axis). At flexion q the
forearm frame is the upper-arm frame turned by q about z.

Run from anywhere: python3 scripts/make_arm_models.py
"""
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EHTM = os.path.join(ROOT, "build", "apps", "ehtm")
SHARED = os.path.join(ROOT, "..", "shared", "data", "holzbaur2005-elbow", "holzbaur2005_elbow.json")

# id, name, function, optimisation group, OpenSim name, Table 5 (VIVA), Table 6 (THUMS v3)
# tables: F_max [kN], l_CEopt [mm], l_SEE0 [mm]
MUSCLES = [
    ("BILH", "Biceps long head", "flexor", "BEF", "BIClong", (0.283, 109.18, 193.62), (0.624, 119.30, 211.58)),
    ("BISH", "Biceps short head", "flexor", "BEF", "BICshort", (0.195, 124.24, 135.66), (0.436, 138.57, 151.30)),
    ("BRAC", "Brachialis", "flexor", "BRAC", "BRA", (0.447, 80.94, 66.47), (0.987, 85.85, 70.50)),
    ("BRAD", "Brachioradialis", "flexor", "BRAD", "BRD", (0.120, 162.82, 108.36), (0.261, 180.59, 120.18)),
    ("TRLO", "Triceps long head", "extensor", "TRLO", "TRIlong", (0.556, 96.00, 204.04), (0.799, 105.62, 203.93)),
    ("TRLA", "Triceps lateral head", "extensor", "MEE", "TRIlat", (0.439, 79.06, 170.19), (0.624, 84.64, 182.20)),
    ("TRME", "Triceps medial head", "extensor", "MEE", "TRImed", (0.439, 59.29, 104.69), (0.624, 65.08, 114.91)),
    ("PRTE", "Pronator teres", "flexor", "MEF", "PT", (0.252, 46.12, 43.56), (0.566, 51.97, 49.09)),
    ("ECRL", "Extensor carpi radialis longus", "flexor", "MEF", "ECRL", (0.139, 76.24, 187.14), (0.305, 83.08, 203.93)),
]

# de Leva (1996, J Biomech 29:1223), Table 4: forearm + hand mass fractions
# (male 1.62 % + 0.61 %, female 1.38 % + 0.56 %) and the reference body
# masses of his samples (male 73.0 kg, female 61.9 kg).
MALE_FOREARM_HAND_KG = (0.0162 + 0.0061) * 73.0
FEMALE_FOREARM_HAND_KG = (0.0138 + 0.0056) * 61.9


def muscle_geometry(shared, osim, scale):
    """Path points (and, for the triceps, the TRI cylinder instead of the
    fitted forearm via point), scaled about the elbow centre."""
    m = shared["muscles"][osim]
    triceps = osim.startswith("TRI")
    points = []
    for p in m["via_point_path"]:
        if triceps and p["name"].endswith("-VIA-F"):
            continue
        xyz = p["xyz_upper_arm_E"] if p["frame"] == "upper_arm" else p["xyz"]
        points.append({"body": p["frame"], "p_m": [round(scale * c, 7) for c in xyz],
                       "name": p["name"].split("(")[0]})
    wrap = None
    if triceps:
        cyl = next(w["object"] for w in m["original_wraps"] if w["wrap_object"] == "TRI")
        wrap = {"center_m": [round(scale * c, 7) for c in cyl["center_in_upper_arm_E"]],
                "axis": [round(row[2], 7) for row in cyl["axes_in_upper_arm_E_columns_xyz"]],
                "radius_m": round(scale * cyl["radius"], 7),
                # Always round the posterior side (positive sense about the
                # cylinder axis): the shorter way flips sides past ~147 deg.
                "sense": "positive"}
    return points, wrap


def main():
    shared = json.load(open(SHARED))
    # Geometry scale of the female arm: the mean ratio of the muscle-tendon
    # lengths l_CEopt + l_SEE0 of Table 5 to those of Table 6 (the paper built
    # Table 6 from Table 5 by each muscle's MTU length change).
    ratios = [(t5[1] + t5[2]) / (t6[1] + t6[2]) for *_, t5, t6 in MUSCLES]
    female_scale = sum(ratios) / len(ratios)

    inertia = shared["forearm_inertia"]
    for arm, table_index, scale, mass in (
        ("viva_female_arm", 5, female_scale, FEMALE_FOREARM_HAND_KG),
        ("thums_v3_male_arm", 6, 1.0, MALE_FOREARM_HAND_KG),
    ):
        mass_ratio = mass / inertia["total_mass_kg"]
        model = {
            "name": arm,
            "description": ("VIVA OpenHBM 50th-percentile female arm (paper Table 5)" if table_index == 5
                            else "THUMS v3 50th-percentile male arm (paper Table 6)"),
            "provenance": {
                "muscle_parameters": f"paper Table {table_index} (kN, mm converted to N, m); Table 1 defaults",
                "geometry": ("Holzbaur et al. 2005 via MoBL-ARMS (shared/data/holzbaur2005-elbow): fixed via points, "
                             "the triceps over the TRI wrapping cylinder"),
                "geometry_scale": scale,
                "geometry_scale_rule": "1 for the male arm; female: mean over the nine muscles of (l_CEopt + l_SEE0) Table 5 / Table 6",
                "forearm_hand_mass": "de Leva 1996 Table 4: (forearm + hand) mass fraction times reference body mass",
                "forearm_hand_inertia": "MoBL-ARMS forearm+hand inertia scaled by mass ratio and geometry_scale^2",
                "path_length_offset_rule": "ehtm calibrate (lib/arm/calibration.h)",
                "generated_by": "scripts/make_arm_models.py",
            },
            "gravity_m_s2": [round(-9.81 * r, 6) for r in shared["frames"]["upper_arm_E"]["R_upper_arm_from_E_rows"][1]],
            "elbow": {
                "location_m": [0.0, 0.0, 0.0],
                "axis": [0.0, 0.0, 1.0],
                "range_deg": [0.0, 150.0],
                "limit_stiffness_N_m_per_rad": 200.0,
                "limit_dissipation_s_per_rad": 1.0,
                "damping_N_m_s_per_rad": 0.0,
            },
            "forearm": {
                "mass_kg": round(mass, 6),
                "com_m": [round(scale * c, 6) for c in inertia["com_in_forearm"]],
                "inertia_about_com_kg_m2": [[round(v * mass_ratio * scale ** 2, 9) for v in row]
                                            for row in inertia["inertia_about_com_forearm_axes"]],
            },
            "muscles": [],
        }
        for mid, name, function, group, osim, t5, t6 in MUSCLES:
            table = t5 if table_index == 5 else t6
            points, wrap = muscle_geometry(shared, osim, scale)
            muscle = {
                "id": mid, "name": name, "function": function, "group": group,
                "path_length_offset_m": 0.0,  # set by `ehtm calibrate` below
                "params": {"F_max": round(table[0] * 1000.0, 6), "l_CEopt": round(table[1] / 1000.0, 8),
                           "l_SEE0": round(table[2] / 1000.0, 8), "activation": {"model": "hatze_simplified"}},
                "path": points,
            }
            if wrap is not None:
                muscle["wrap_cylinder"] = wrap
            model["muscles"].append(muscle)
        out = os.path.join(ROOT, "models", arm + ".json")
        with open(out, "w") as f:
            json.dump(model, f, indent=1)
            f.write("\n")
        subprocess.run([EHTM, "calibrate", "--model", out, "--out", out], check=True)
        model = json.load(open(out))
        print(f"  scale {scale:.4f}, forearm+hand {mass:.3f} kg, offsets (mm): " +
              ", ".join(f"{m['id']} {1000 * m['path_length_offset_m']:.1f}" for m in model["muscles"]))


if __name__ == "__main__":
    sys.exit(main())
