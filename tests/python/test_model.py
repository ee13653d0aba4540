"""`ehtm.Model` on OpenSim models: the same numbers as `ehtm geometry` and
`ehtm simulate --model`, moment arms that are -dl/dq of the lengths, and bad
arguments as InputError.

Run by CTest with PYTHONPATH=<build>/python and EHTM_BINARY set.
"""

import csv
import os
import subprocess
import tempfile

import numpy as np
import pytest

import ehtm

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
BINARY = os.environ.get("EHTM_BINARY", os.path.join(ROOT, "build", "apps", "ehtm"))
ARM26 = os.path.join(ROOT, "models", "opensim", "arm26.osim")
LEG = os.path.join(ROOT, "models", "opensim", "leg6dof9musc.osim")
PROTOCOL = os.path.join(ROOT, "experiments", "arm26", "cocontraction_hold.json")


def test_reads_arm26s_coordinates_and_muscles():
    m = ehtm.Model.from_file(ARM26)
    assert [c["name"] for c in m.coordinates] == ["r_shoulder_elev", "r_elbow_flex"]
    assert m.coordinates[1]["kind"] == "rotational"
    assert m.coordinates[1]["range"][1] == pytest.approx(2.26892803)
    assert m.muscle_names == ["TRIlong", "TRIlat", "TRImed", "BIClong", "BICshort", "BRA"]


@pytest.mark.parametrize("path", [ARM26, LEG])
def test_moment_arms_are_minus_the_slope_of_the_lengths(path):
    m = ehtm.Model.from_file(path)
    free = [c for c in m.coordinates if not c["locked"]]
    q0 = {c["name"]: c["range"][0] + 0.45 * (c["range"][1] - c["range"][0]) for c in free}
    h = 1e-6
    for c in free:
        name = c["name"]
        postures = {k: np.full(3, v) for k, v in q0.items()}
        postures[name] = q0[name] + np.array([0.0, h, -h])
        g = m.geometry(postures)
        for muscle in m.muscle_names:
            r = g.get(f"{muscle}_r_{name}_m")
            if r is None:
                continue
            l = g[f"{muscle}_l_MTU_m"]
            tol = 1e-3 if muscle == "TRIlong" else 1e-8  # docs/opensim.md
            assert r[0] == pytest.approx(-(l[1] - l[2]) / (2 * h), abs=tol), (muscle, name)


def test_geometry_is_the_commands_table():
    m = ehtm.Model.from_file(ARM26)
    q = np.array([[0.1, 0.5], [0.2, 1.5]])
    g = m.geometry(q)
    with tempfile.TemporaryDirectory() as d:
        at, out = os.path.join(d, "at.csv"), os.path.join(d, "g.csv")
        with open(at, "w") as f:
            f.write("r_shoulder_elev,r_elbow_flex\n0.1,0.5\n0.2,1.5\n")
        subprocess.run([BINARY, "geometry", "--model", ARM26, "--at", at, "--out", out],
                       check=True, capture_output=True, timeout=60)
        with open(out) as f:
            rows = list(csv.reader(f))
    assert rows[0] == list(g)
    for i, row in enumerate(rows[1:]):
        for name, cell in zip(rows[0], row):
            assert float(cell) == float("%.10g" % g[name][i]), name


def test_a_run_is_the_commands_run():
    m = ehtm.Model.from_file(ARM26)
    run = m.simulate(PROTOCOL)
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "run.csv")
        subprocess.run([BINARY, "simulate", "--model", ARM26, "--protocol", PROTOCOL, "--out",
                        out], check=True, capture_output=True, timeout=60)
        with open(out) as f:
            rows = list(csv.reader(f))
    last = dict(zip(rows[0], rows[-1]))
    assert float(last["r_elbow_flex_deg"]) == float("%.10g" % run.coordinates["r_elbow_flex"][-1])
    assert float(last["BRA_F_MTU"]) == float("%.10g" % run.muscles["BRA"].F_MTU[-1])
    assert abs(run.speeds["r_elbow_flex"][-1]) < 1e-2  # at rest


def _sto(name):
    """A table of tests/data/opensim/arm26_cmc/ as {column: array}."""
    lines = open(os.path.join(ROOT, "tests", "data", "opensim", "arm26_cmc", name)).read() \
        .splitlines()
    at = lines.index("endheader")
    data = np.array([[float(x) for x in line.split()] for line in lines[at + 2:] if line.strip()])
    return {c: data[:, k] for k, c in enumerate(lines[at + 1].split("\t"))}


def test_arm26s_lengthening_speeds_are_opensims_under_computed_muscle_control():
    """OpenSim's CMC tutorial output on Arm26 (the elbow from 0 to 90 deg in
    a second): each muscle's lengthening speed is -(sum of r_c u_c) through
    our moment arms, and its l_MTU changes by the integral of OpenSim's
    speeds. Measured: moment arms within 0.12 mm of what OpenSim's speeds
    imply (median 0.001-0.008 mm), l_MTU changes within 0.034 mm."""
    q, u, v = (_sto(f"arm26_{n}.sto") for n in ("Kinematics_q", "Kinematics_u",
                                                 "Actuation_speed"))
    m = ehtm.Model.from_file(ARM26)
    g = m.geometry({c: np.radians(q[c]) for c in ("r_shoulder_elev", "r_elbow_flex")})
    u_rad = {c: np.radians(u[c]) for c in ("r_shoulder_elev", "r_elbow_flex")}
    fast = np.abs(u_rad["r_elbow_flex"]) > 0.5  # rad/s: a speed error reads as an r error
    t = v["time"]
    for name in m.muscle_names:
        ours = -sum(g[f"{name}_r_{c}_m"] * u_rad[c] for c in u_rad if f"{name}_r_{c}_m" in g)
        implied = np.abs((ours - v[name])[fast] / u_rad["r_elbow_flex"][fast])
        assert implied.max() < 0.3e-3 and np.median(implied) < 0.02e-3, name
        integral = np.concatenate([[0], np.cumsum(0.5 * (v[name][1:] + v[name][:-1]) *
                                                  np.diff(t))])
        change = g[name + "_l_MTU_m"] - g[name + "_l_MTU_m"][0]
        assert np.abs(change - integral).max() < 0.1e-3, name
        assert np.abs(change).max() > 5e-3, name  # the motion moves every muscle


def test_the_elbow_format_reads_as_a_model_with_the_elbows_moment_arms():
    """The elbow format as a multibody model: its one coordinate, and the
    moment arms of `ehtm torque-angle` (the elbow's own kinematics, printed
    to 10 digits) from the general path."""
    path = os.path.join(ROOT, "models", "viva_female_arm.json")
    m = ehtm.Model.from_file(path)
    assert [c["name"] for c in m.coordinates] == ["elbow"]
    assert m.muscle_names[:2] == ["BILH", "BISH"]
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "ta.csv")
        subprocess.run([BINARY, "torque-angle", "--model", path, "--out", out], check=True,
                       capture_output=True)
        with open(out, newline="") as f:
            rows = list(csv.DictReader(f))
    angles = np.radians([float(r["angle_deg"]) for r in rows])
    g = m.geometry({"elbow": angles})
    for name in m.muscle_names:
        expected = np.array([float(r[name + "_moment_arm_m"]) for r in rows])
        assert np.allclose(g[name + "_r_elbow_m"], expected, rtol=1e-9, atol=1e-13), name


@pytest.mark.parametrize("postures, words", [
    ({"knee": 0.1}, ["knee", "not a coordinate"]),
    ({"r_elbow_flex": 1e4}, ["r_elbow_flex", "10000", "unclamped"]),
    ({"r_elbow_flex": float("nan")}, ["r_elbow_flex", "finite"]),
    (np.zeros((2, 3)), ["shape"]),
    ("x", ["postures"]),
])
def test_bad_postures_are_input_errors(postures, words):
    m = ehtm.Model.from_file(ARM26)
    with pytest.raises(ehtm.InputError) as e:
        m.geometry(postures)
    for w in words:
        assert w in str(e.value)


def test_bad_files_and_protocols_are_input_errors():
    with pytest.raises(ehtm.InputError, match="missing.osim"):
        ehtm.Model.from_file(os.path.join(ROOT, "missing.osim"))
    m = ehtm.Model.from_file(ARM26)
    with pytest.raises(ehtm.InputError, match="stimulation.*biceps"):
        m.simulate({"duration_s": 0.1, "stimulation": {"biceps": 0.2}})


def read_sto(path):
    """An OpenSim storage or motion file: its column names and numbers."""
    with open(path) as f:
        lines = f.read().splitlines()
    start = next(k for k, line in enumerate(lines) if line.strip() == "endheader") + 1
    return lines[start].split(), np.array([[float(x) for x in line.split()]
                                           for line in lines[start + 1:] if line.strip()])


def test_opensims_static_optimization_balances_through_our_moment_arms():
    """OpenSim's static optimization of Arm26 (opensim-core's test reference)
    found muscle forces whose torques through OpenSim's moment arms equal the
    inverse dynamics. Through ours they must too: the residual per newton of
    force is a force-weighted moment-arm difference. Measured: 0.10 mm at
    the elbow, 0.26 mm at the shoulder (the optimisation's 6 Hz filtering of
    the coordinates included)."""
    d = os.path.join(ROOT, "tests", "data", "opensim", "arm26_static_optimization")
    names, force = read_sto(os.path.join(d, "std_arm26_StaticOptimization_force.sto"))
    _, torque = read_sto(os.path.join(d, "std_arm26_InverseDynamics.sto"))
    q_names, q = read_sto(os.path.join(d, "arm26_InverseKinematics.mot"))
    assert len(force) == len(torque) == len(q) == 121
    m = ehtm.Model.from_file(ARM26)
    g = m.geometry({n: np.radians(q[:, q_names.index(n)])  # the file is in degrees
                    for n in ("r_shoulder_elev", "r_elbow_flex")})
    for j, c in enumerate(("r_shoulder_elev", "r_elbow_flex")):
        total, weight = np.zeros(len(force)), np.zeros(len(force))
        for i, muscle in enumerate(names[1:]):
            r = g.get(f"{muscle}_r_{c}_m")
            if r is not None:
                total += force[:, 1 + i] * r
                weight += np.abs(force[:, 1 + i])
        residual = total - torque[:, 1 + j]
        assert np.abs(torque[:, 1 + j]).max() > 2.5  # N m: a motion that loads both joints
        assert (np.abs(residual) / weight).max() < 0.5e-3, c  # m


REACH = os.path.join(ROOT, "experiments", "arm26", "reach.json")


def test_equilibria_over_postures_are_the_commands():
    m = ehtm.Model.from_file(ARM26)
    postures = [{"r_shoulder_elev": 0, "r_elbow_flex": 30},
                {"r_shoulder_elev": 40, "r_elbow_flex": 80}]
    eps = m.find_equilibria(postures, starts=2)
    assert eps["all_verified"]
    assert [p["posture_deg"] for p in eps["equilibria"]] == postures
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "postures.json")
        with open(path, "w") as f:
            f.write(str(postures).replace("'", '"'))
        out = os.path.join(d, "eps.json")
        subprocess.run([BINARY, "optimise", "--model", ARM26, "--postures", path, "--starts",
                        "2", "--quiet", "--out", out], check=True, capture_output=True)
        import json
        with open(out) as f:
            cli = json.load(f)
    for a, b in zip(eps["equilibria"], cli["equilibria"]):
        assert a["stimulation"] == b["stimulation"]
        assert a["lambda_m"] == b["lambda_m"]
    with pytest.raises(ehtm.InputError, match="r_shoulder_elev"):
        m.find_equilibria([{"r_elbow_flex": 30}])
    with pytest.raises(ehtm.InputError, match="criterion"):
        m.find_equilibria(postures, criterion="laziness")


def test_the_reach_study_from_python_scores_the_rows_as_the_command():
    import json
    with open(REACH) as f:
        protocol = json.load(f)
    protocol["controllers"] = ["hybrid_kistemaker", {"name": "lambda_stiff", "type": "lambda",
                                                     "kp": 80, "kd_s": 16}]
    m = ehtm.Model.from_file(ARM26)
    with tempfile.TemporaryDirectory() as d:
        r = m.reach(protocol, out_dir=d)
        with open(os.path.join(d, "table.csv")) as f:
            table = list(csv.DictReader(f))
        assert os.path.exists(os.path.join(d, "lambda_stiff.mot"))
    frame = r.to_pandas()
    assert list(frame["controller"]) == ["hybrid_kistemaker", "lambda_stiff"]
    for rec, row in zip(r.records, table):
        assert float(row["mse_deg2"]) == pytest.approx(rec["mse_deg2"], rel=1e-8)
        assert rec["hold_error_step2_deg"] < 2.0
    run = r.runs["lambda_stiff"]
    assert run["t"][-1] == pytest.approx(protocol["end_time_s"])
    assert run["r_elbow_flex_deg"][-1] == pytest.approx(110, abs=2)
    assert r.reference["r_shoulder_elev_deg"][-1] == pytest.approx(10)
    assert len(r.equilibria["equilibria"]) == 3
    with pytest.raises(ehtm.InputError, match="switch_times_s"):
        m.reach(dict(protocol, switch_times_s=[0.0]))
