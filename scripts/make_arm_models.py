#!/usr/bin/env python3
"""Writes models/viva_female_arm.json and models/thums_v3_male_arm.json.

Inputs (all documented in models/README.md):
  - the paper's Tables 5 and 6 (F_max [kN], l_CEopt [mm], l_SEE0 [mm]), typed
    here from the paper and converted to SI;
  - path points and forearm inertia from ../shared/data/holzbaur2005-elbow
    (Holzbaur et al. 2005 geometry via MoBL-ARMS, 50th-percentile male);
  - the calibration rule for the path-length offsets (see below).

Frames: 'upper_arm' is the shared data's elbow-aligned humerus frame
upper_arm_E (origin at the elbow centre, z = flexion axis); 'forearm' is the
forearm frame (origin at the elbow centre, z = flexion axis). At flexion q the
forearm frame is the upper-arm frame turned by q about z.

Run from the repository root: python3 scripts/make_arm_models.py
"""
import json
import math
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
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

# Table 1 values that the offset rule needs (SI).
DU_SEENLL, DU_SEEL, L_PEE0, NU_PEE, F_PEE, DW_DES = 0.0425, 0.017, 0.95, 2.5, 2.0, 0.45

# de Leva (1996, J Biomech 29:1223), Table 4: forearm + hand mass fractions
# (male 1.62 % + 0.61 %, female 1.38 % + 0.56 %) and the reference body
# masses of his samples (male 73.0 kg, female 61.9 kg).
MALE_FOREARM_HAND_KG = (0.0162 + 0.0061) * 73.0
FEMALE_FOREARM_HAND_KG = (0.0138 + 0.0056) * 61.9

# The paper tuned l_SEE0 so that each arm's maximum isometric torque peaks
# near 90 deg for flexors and for extensors (appendix D.2). Here Tables 5/6
# stay as they are and the path-length offsets are chosen instead: within a
# functional group every muscle gets the offset that puts its fully active
# fibre in force equilibrium exactly at l_CEopt at one calibration angle
# theta_c, and theta_c is the one (1 deg grid) whose summed group torque
# (q = 1, fibres in equilibrium) peaks closest to 90 deg. theta_c may lie
# beyond the joint range (it is a parameter of the rule, not a posture): the
# via-point triceps loses lever arm with flexion, so its fibres must sit on
# the ascending limb at 90 deg for the extensor torque to peak there.
TARGET_PEAK_DEG = 90.0


def rz(q, p):
    c, s = math.cos(q), math.sin(q)
    return [c * p[0] - s * p[1], s * p[0] + c * p[1], p[2]]


def path_length(points, q):
    pts = [p["p_m"] if p["body"] == "upper_arm" else rz(q, p["p_m"]) for p in points]
    return sum(math.dist(a, b) for a, b in zip(pts, pts[1:]))


def tendon_length_at_force(F, F_max, l_SEE0):
    """l_SEE carrying F on the SEE curve (Eqs. A7, A8), dF_SEE0 = 0.4 F_max."""
    dF = 0.4 * F_max
    l_nll = (1 + DU_SEENLL) * l_SEE0
    if F >= dF:
        return l_nll + (F - dF) / (dF / (DU_SEEL * l_SEE0))
    nu = DU_SEENLL / DU_SEEL
    K_nl = dF / (DU_SEENLL * l_SEE0) ** nu
    return l_SEE0 + (F / K_nl) ** (1 / nu)


def calibration_offset(points, F_max, l_CEopt, l_SEE0, theta_c_deg):
    """Offset such that at theta_c a fully active fibre in force equilibrium is
    at l_CEopt: l_MTU(theta_c) = l_CEopt + l_SEE(F_max + F_PEE(l_CEopt))."""
    K_PEE = F_PEE * F_max / (l_CEopt * (DW_DES + 1 - L_PEE0)) ** NU_PEE
    F = F_max + K_PEE * (l_CEopt - L_PEE0 * l_CEopt) ** NU_PEE
    target = l_CEopt + tendon_length_at_force(F, F_max, l_SEE0)
    return target - path_length(points, math.radians(theta_c_deg))


def see_force(l_SEE, F_max, l_SEE0):
    dF = 0.4 * F_max
    l_nll = (1 + DU_SEENLL) * l_SEE0
    if l_SEE <= l_SEE0:
        return 0.0
    if l_SEE < l_nll:
        nu = DU_SEENLL / DU_SEEL
        return dF / (DU_SEENLL * l_SEE0) ** nu * (l_SEE - l_SEE0) ** nu
    return dF + dF / (DU_SEEL * l_SEE0) * (l_SEE - l_nll)


def active_force(l_MTU, F_max, l_CEopt, l_SEE0):
    """MTU force at q = 1 with the fibre in force equilibrium (bisection)."""
    K_PEE = F_PEE * F_max / (l_CEopt * (DW_DES + 1 - L_PEE0)) ** NU_PEE

    def residual(l_CE):
        x = l_CE / l_CEopt - 1
        w, nu = (DW_DES, 1.5) if x >= 0 else (0.45, 3.0)
        f_isom = math.exp(-abs(x / w) ** nu)
        f_pee = K_PEE * (l_CE - L_PEE0 * l_CEopt) ** NU_PEE if l_CE > L_PEE0 * l_CEopt else 0.0
        return see_force(l_MTU - l_CE, F_max, l_SEE0) - F_max * f_isom - f_pee

    lo, hi = 0.0, l_MTU
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if residual(mid) > 0 else (lo, mid)
    return see_force(l_MTU - 0.5 * (lo + hi), F_max, l_SEE0)


def group_peak_deg(muscles, theta_c):
    """Angle (1 deg grid, 30-150 deg) of the summed torque's peak."""
    offsets = [calibration_offset(pts, F, lo, ls, theta_c) for pts, F, lo, ls in muscles]
    best, best_angle = -1.0, None
    for a in range(30, 151):
        q, h = math.radians(a), 1e-5
        torque = 0.0
        for (pts, F, lo, ls), off in zip(muscles, offsets):
            arm = -(path_length(pts, q + h) - path_length(pts, q - h)) / (2 * h)
            torque += abs(arm) * active_force(path_length(pts, q) + off, F, lo, ls)
        if torque > best:
            best, best_angle = torque, a
    return best_angle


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
                "geometry": "Holzbaur et al. 2005 via MoBL-ARMS (shared/data/holzbaur2005-elbow), fixed via points",
                "geometry_scale": scale,
                "geometry_scale_rule": "1 for the male arm; female: mean over the nine muscles of (l_CEopt + l_SEE0) Table 5 / Table 6",
                "forearm_hand_mass": "de Leva 1996 Table 4: (forearm + hand) mass fraction times reference body mass",
                "forearm_hand_inertia": "MoBL-ARMS forearm+hand inertia scaled by mass ratio and geometry_scale^2",
                "path_length_offset_rule": ("per functional group, at the calibration angle a fully active muscle (q = 1) "
                                            "in force equilibrium has l_CE = l_CEopt; the angle is chosen so that the "
                                            "group's isometric torque peaks closest to 90 deg"),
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
        built = []
        for mid, name, function, group, osim, t5, t6 in MUSCLES:
            table = t5 if table_index == 5 else t6
            F_max, l_CEopt, l_SEE0 = table[0] * 1000.0, table[1] / 1000.0, table[2] / 1000.0
            points = []
            for p in shared["muscles"][osim]["via_point_path"]:
                xyz = p["xyz_upper_arm_E"] if p["frame"] == "upper_arm" else p["xyz"]
                points.append({"body": p["frame"], "p_m": [round(scale * c, 7) for c in xyz], "name": p["name"].split("(")[0]})
            built.append((mid, name, function, group, points, F_max, l_CEopt, l_SEE0))
        theta_c = {}
        for function in ("flexor", "extensor"):
            members = [(b[4], b[5], b[6], b[7]) for b in built if b[2] == function]
            theta_c[function] = min(range(40, 201),
                                    key=lambda t: (abs(group_peak_deg(members, t) - TARGET_PEAK_DEG), abs(t - 90)))
        model["provenance"]["calibration_angle_deg"] = theta_c
        for mid, name, function, group, points, F_max, l_CEopt, l_SEE0 in built:
            offset = calibration_offset(points, F_max, l_CEopt, l_SEE0, theta_c[function])
            model["muscles"].append({
                "id": mid,
                "name": name,
                "function": function,
                "group": group,
                "path_length_offset_m": round(offset, 7),
                "params": {"F_max": round(F_max, 6), "l_CEopt": round(l_CEopt, 8), "l_SEE0": round(l_SEE0, 8),
                           "activation": {"model": "hatze_simplified"}},
                "path": points,
            })
        out = os.path.join(ROOT, "models", arm + ".json")
        with open(out, "w") as f:
            json.dump(model, f, indent=1)
            f.write("\n")
        print(f"{out}: calibration angles {theta_c}, scale {scale:.4f}, forearm+hand {mass:.3f} kg, offsets (mm): " +
              ", ".join(f"{m['id']} {1000 * m['path_length_offset_m']:.1f}" for m in model["muscles"]))


if __name__ == "__main__":
    sys.exit(main())
