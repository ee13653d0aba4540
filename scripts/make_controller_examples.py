#!/usr/bin/env python3
"""Writes the controller example protocols in experiments/examples/ for both
arms: lambda, both hybrids, Golgi tendon organ feedback and the stretch reflex.

The lambda targets are the fibre lengths of the hand-found co-contraction
that holds the elbow at 90 deg (cocontraction_hold_90deg_<arm>.json), measured
by running it with the elbow locked (`ehtm simulate`, so the build must
exist). For the pure lambda controller each target sits below that length by
STIM l_CEopt / kp, so that the feedback alone gives the same steady STIM.
Every example applies a 1 N m flexing torque from 1 s to show the stiffness.
"""
import csv
import json
import os
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EHTM = os.path.join(ROOT, "build", "apps", "ehtm")
EXAMPLES = os.path.join(ROOT, "experiments", "examples")
KP, KD = 3.0, 1.0
GOLGI_GAIN = 0.1
LOAD = [{"type": "elbow_torque", "schedule": "0:0,1:0,1:1"}]


def settled_fibres(arm, model):
    protocol = json.load(open(os.path.join(EXAMPLES, f"cocontraction_hold_90deg_{arm}.json")))
    protocol["duration_s"] = 1.0
    protocol["hold_until_s"] = 0.99  # locked while the fibres settle
    with tempfile.TemporaryDirectory() as tmp:
        p, out = os.path.join(tmp, "p.json"), os.path.join(tmp, "out.csv")
        json.dump(protocol, open(p, "w"))
        subprocess.run([EHTM, "simulate", "--model", model, "--protocol", p, "--out", out],
                       check=True, capture_output=True)
        row = [r for r in csv.DictReader(open(out)) if abs(float(r["t"]) - 0.99) < 1e-9][0]
    return protocol, row


def write(name, protocol):
    path = os.path.join(EXAMPLES, name)
    with open(path, "w") as f:
        json.dump(protocol, f, indent=1)
        f.write("\n")
    print("wrote", path)


def main():
    for arm, model_file in (("viva", "viva_female_arm.json"), ("thums", "thums_v3_male_arm.json")):
        model_path = os.path.join(ROOT, "models", model_file)
        model = json.load(open(model_path))
        base, row = settled_fibres(arm, model_path)
        stim = {}
        for m in model["muscles"]:
            stim[m["id"]] = base["stimulation"].get(m["id"], base["stimulation"].get(m["group"], 0.0))
        common = {"start_angle_deg": 90, "duration_s": 2.0, "dt_out_s": 0.001, "gravity": False,
                  "initial_activation": "steady", "integrator": base["integrator"], "loads": LOAD}
        # Kistemaker's hybrid, whose feedback may inhibit, oscillates and
        # saturates with kd = 1 s and a 25 ms delay (the standard one, which
        # only excites, holds): its example uses 10 ms.
        for kind, delay in (("lambda", 0.0), ("hybrid_kistemaker", 0.01), ("hybrid_standard", 0.025)):
            controllers = {}
            for m in model["muscles"]:
                l_eq = float(row[m["id"] + "_l_CE"])
                shift = stim[m["id"]] * m["params"]["l_CEopt"] / KP if kind == "lambda" else 0.0
                c = {"type": kind, "lambda_m": round(l_eq - shift, 9), "kp": KP, "kd_s": KD,
                     "delay_s": delay}
                if kind != "lambda":
                    c["stim_open"] = stim[m["id"]]
                controllers[m["id"]] = c
            p = dict(common)
            p["description"] = (f"{kind} control holding 90 deg ({arm} arm, gravity off), neural delay {delay} s; "
                                "targets from the co-contraction hold (scripts/make_controller_examples.py); "
                                "a 1 N m flexing torque from 1 s")
            if kind == "lambda":
                p["initial_activation"] = "rest"
                p["hold_until_s"] = 0.5  # the feedback builds the activation while locked
            p["controllers"] = controllers
            write(f"{kind}_hold_90deg_{arm}.json", p)
        # Golgi tendon organ feedback on the co-contraction hold: each muscle's
        # reference is its own tendon force there, so the term is 0 at rest and
        # acts only on the load's change; positive force feedback (gain 1,
        # 20 ms: Geyer and Herr 2010) stiffens the hold against the load of the
        # other examples (with golgi_gain 0 it is the plain co-contraction).
        golgi = {}
        for m in model["muscles"]:
            golgi[m["id"]] = {"type": "alpha", "stim_open": stim[m["id"]], "golgi_gain": GOLGI_GAIN,
                              "golgi_delay_s": 0.02,
                              "golgi_reference": round(float(row[m["id"] + "_F_MTU"]) / m["params"]["F_max"], 9)}
        p = {k: v for k, v in base.items() if k not in ("stimulation", "description")}
        p["duration_s"] = 2.0
        p["loads"] = LOAD
        p["description"] = (f"The co-contraction hold of cocontraction_hold_90deg_{arm}.json with excitatory Golgi "
                            f"tendon organ feedback (gain {GOLGI_GAIN}, 20 ms, each reference the muscle's tendon "
                            "force at the hold) against a 1 N m flexing torque from 1 s; with golgi_gain 0 (the "
                            "plain co-contraction) the same load deflects the elbow further")
        p["controllers"] = golgi
        write(f"golgi_hold_90deg_{arm}.json", p)
        reflex = {"description": (f"Stretch reflex ({arm} arm): released at 100 deg under gravity, the flexors "
                                  "run the reflex (omega 2 %, t_contr 0.1 s, tau 20 ms); extensors passive"),
                  "start_angle_deg": 100, "duration_s": 1.0, "dt_out_s": 0.001,
                  "controllers": {g: {"type": "reflex", "omega": 0.02, "t_contr_s": 0.1, "tau_s": 0.02}
                                  for g in ("BEF", "BRAC", "BRAD", "MEF")}}
        write(f"reflex_drop_{arm}.json", reflex)


if __name__ == "__main__":
    main()
