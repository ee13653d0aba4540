"""`import ehtm`: the same numbers, validation and errors as the CLI.

Run by CTest with PYTHONPATH=<build>/python and EHTM_BINARY set; from the
source tree: PYTHONPATH=build/python /usr/bin/python3 -m pytest tests/python
(EHTM_BINARY=build/apps/ehtm).
"""

import csv
import gc
import json
import math
import os
import subprocess
import tempfile
import threading

import numpy as np
import pytest

import ehtm

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
DATA = os.path.join(ROOT, "tests", "data")
BINARY = os.environ.get("EHTM_BINARY", os.path.join(ROOT, "build", "apps", "ehtm"))
TWO_ARM = os.path.join(DATA, "two_muscle_arm.json")
TWO_PROTOCOL = os.path.join(DATA, "two_muscle_protocol.json")
MUSCLE = os.path.join(DATA, "muscle.json")


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def g10(x):
    """A number as the CLI writes it (10 significant digits)."""
    return "%.10g" % x


@pytest.mark.parametrize("integrator", ["rk_merson", "dormand_prince"])
def test_simulate_gives_the_cli_rows_bit_for_bit(integrator):
    # dormand_prince steps with the arm's direct right-hand side; its rows
    # (forces included) come out the same through either door.
    with open(TWO_PROTOCOL) as f:
        protocol = json.load(f)
    protocol["integrator"]["name"] = integrator
    with tempfile.TemporaryDirectory() as d:
        protocol_file = os.path.join(d, "protocol.json")
        with open(protocol_file, "w") as f:
            json.dump(protocol, f)
        out = os.path.join(d, "run.csv")
        subprocess.run([BINARY, "simulate", "--model", TWO_ARM, "--protocol", protocol_file,
                        "--out", out], check=True, capture_output=True)
        header, rows = read_csv(out)
    run = ehtm.Arm.from_file(TWO_ARM).simulate(protocol)
    assert run.columns == header
    assert len(run.t) == len(rows) == 31
    for c, name in enumerate(header):
        assert [g10(v) for v in run[name]] == [r[c] for r in rows], name
    # The same protocol as a file, and its muscles' arrays by id.
    if integrator == "rk_merson":
        again = ehtm.Arm.from_file(TWO_ARM).simulate(TWO_PROTOCOL)
        assert np.array_equal(again.angle_deg, run.angle_deg)
    assert np.array_equal(run.muscles["BRAC"].F_MTU, run["BRAC_F_MTU"])
    assert run.to_pandas().shape == (31, len(header))


def test_the_default_accuracy_follows_the_delay():
    # An accuracy of 0 (the default) is the tighter one only where a
    # controller reads a delayed signal (the fixture's extensor, 20 ms).
    with open(TWO_PROTOCOL) as f:
        protocol = json.load(f)
    protocol["integrator"] = {"name": "dormand_prince"}
    arm = ehtm.Arm.from_file(TWO_ARM)
    delayed = arm.simulate(protocol)
    protocol["controllers"]["TRLA"]["delay_s"] = 0.0
    undelayed = arm.simulate(protocol)
    assert (delayed.accuracy, undelayed.accuracy) == (5e-7, 2e-6)
    protocol["integrator"]["accuracy"] = 1e-5
    assert arm.simulate(protocol).accuracy == 1e-5
    # the looser default takes fewer steps for the same run
    assert undelayed.steps < arm.simulate(dict(protocol, integrator={
        "name": "dormand_prince", "accuracy": 5e-7})).steps


def test_simulate_muscle_gives_the_cli_rows_bit_for_bit():
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "m.csv")
        subprocess.run([BINARY, "muscle", "--params", MUSCLE, "--lmtu", "0.31", "--duration",
                        "0.3", "--stim", "0:0,0.1:0,0.1:1", "--out", out], check=True,
                       capture_output=True)
        header, rows = read_csv(out)
    r = ehtm.simulate_muscle(ehtm.Muscle.from_file(MUSCLE), 0.31, stim=[(0, 0), (0.1, 0), (0.1, 1)],
                             duration=0.3)
    assert r.columns == header
    for c, name in enumerate(header):
        assert [g10(v) for v in r[name]] == [row[c] for row in rows], name


@pytest.mark.parametrize("make, field", [
    (lambda: ehtm.Muscle({"F_max": -1, "l_CEopt": 0.1, "l_SEE0": 0.2}), "'F_max' = -1"),
    (lambda: ehtm.Muscle({"F_max": float("nan"), "l_CEopt": 0.1, "l_SEE0": 0.2}), "'F_max'"),
    (lambda: ehtm.Muscle({"F_max": 1.0, "l_CEopt": 0.1}), "'l_SEE0' is missing"),
    (lambda: ehtm.Muscle({"F_max": 1.0, "l_CEopt": 0.1, "l_SEE0": 0.2, "Fmax": 2}), "'Fmax'"),
    (lambda: ehtm.Muscle({"F_max": "big", "l_CEopt": 0.1, "l_SEE0": 0.2}), "'F_max' must be"),
    (lambda: ehtm.Muscle({"F_max": 1.0, "l_CEopt": 0.1, "l_SEE0": 0.2, 3: 1}), "not a string"),
    (lambda: ehtm.Muscle.from_file("/nonexistent.json"), "/nonexistent.json"),
    (lambda: ehtm.Muscle([1, 2]), "expected a dict"),
    (lambda: ehtm.Arm({"name": "x"}), "'gravity_m_s2' is missing"),
    (lambda: ehtm.Arm.from_file(TWO_ARM).simulate({"start_angle_deg": 400, "duration_s": 1}),
     "'start_angle_deg' = 400"),
    (lambda: ehtm.Arm.from_file(TWO_ARM).simulate({"start_angle_deg": 90, "duration_s": 1,
                                                  "controllers": {"BRAC": {"type": "lambda",
                                                                           "lambda_m": 0.1,
                                                                           "delay_s": 1e-9}}}),
     "'delay_s' = 1e-09"),
    (lambda: ehtm.Arm.from_file(TWO_ARM).simulate(42), "42"),
    (lambda: ehtm.simulate_muscle(ehtm.Muscle.from_file(MUSCLE), 0.31, stim=1.5), "'stim' = 1.5"),
    (lambda: ehtm.simulate_muscle(ehtm.Muscle.from_file(MUSCLE), [], stim=0), "l_MTU_m"),
    (lambda: ehtm.simulate_muscle(ehtm.Muscle.from_file(MUSCLE), 0.1), "slack"),
    (lambda: ehtm.find_equilibria(ehtm.Arm.from_file(TWO_ARM), [170], starts=1), "170"),
    (lambda: ehtm.find_equilibria(ehtm.Arm.from_file(TWO_ARM), [90], starts=-1), "'starts' = -1"),
    (lambda: ehtm.find_equilibria(ehtm.Arm.from_file(TWO_ARM), [90], criterion="comfort"),
     "'criterion'"),
    (lambda: ehtm.kistemaker({"start_angle_deg": 45}, ehtm.Arm.from_file(TWO_ARM),
                             ehtm.Arm.from_file(TWO_ARM)), "'target_angles_deg' is missing"),
    (lambda: ehtm.mse([0, 1], [0], [0, 1], [0, 1], 0, 1), "equal"),
    (lambda: ehtm.mse([0, 1], [0, float("nan")], [0, 1], [0, 1], 0, 1), "not finite"),
    (lambda: ehtm.peak_velocity([], [], 0, 1), "non-zero length"),
    (lambda: ehtm.Muscle.from_file(MUSCLE).forces([0.1, 0.1], [0.3], [0, 0, 0], 0.5), "broadcast"),
    (lambda: ehtm.Muscle.from_file(MUSCLE).forces(float("nan"), 0.3, 0, 0.5), "l_CE"),
])
def test_bad_input_raises_input_error_naming_the_field(make, field):
    with pytest.raises(ehtm.InputError) as info:
        make()
    assert isinstance(info.value, ValueError)
    assert field in str(info.value)


def test_a_failed_run_raises_simulation_error_with_its_partial_run():
    protocol = {"start_angle_deg": 90, "duration_s": 1.0, "dt_out_s": 0.01,
                "integrator": {"name": "explicit_euler", "fixed_step_s": 0.01},
                "stimulation": {"BRAC": 1.0}}
    with pytest.raises(ehtm.SimulationError) as info:
        ehtm.Arm.from_file(TWO_ARM).simulate(protocol)
    e = info.value
    assert "simulation failed at t = " in e.reason
    assert 0 < e.time_s < 1.0
    assert 1 < len(e.run.t) and e.run.t[-1] <= e.time_s
    assert np.all(np.isfinite(e.run.angle_deg))


def test_vectorised_forces_equal_the_scalar_ones_and_balance():
    m = ehtm.Muscle.from_file(MUSCLE)
    rng = np.random.default_rng(1)
    p = m.to_dict()
    l_CE = p["l_CEopt"] * rng.uniform(0.6, 1.4, (4, 50))
    l_MTU = l_CE + p["l_SEE0"] * rng.uniform(1.0, 1.05, (4, 50))
    v_MTU = rng.uniform(-0.5, 0.5, (4, 50))
    q = rng.uniform(0.01, 1.0, (4, 50))
    f = m.forces(l_CE, l_MTU, v_MTU, q)
    assert f["F_MTU"].shape == (4, 50)
    for i, j in [(0, 0), (1, 7), (3, 49)]:
        one = m.forces(l_CE[i, j], l_MTU[i, j], v_MTU[i, j], q[i, j])
        assert one["F_CE"] == f["F_CE"][i, j] and one["v_CE"] == f["v_CE"][i, j]
    # The force balance of the contraction dynamics: F_CE + F_PEE = F_SEE + F_SDE.
    residual = f["F_CE"] + f["F_PEE"] - f["F_SEE"] - f["F_SDE"]
    assert np.max(np.abs(residual)) < 1e-9 * p["F_max"]
    assert np.array_equal(m.contraction_velocity(l_CE, l_MTU, v_MTU, q), f["v_CE"])


def rss_kb():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise RuntimeError("no VmRSS")


def test_a_thousand_runs_do_not_grow_the_process():
    arm = ehtm.Arm.from_file(TWO_ARM)
    protocol = {"start_angle_deg": 90, "duration_s": 0.02, "dt_out_s": 0.01,
                "stimulation": {"BRAC": 0.2}}
    for _ in range(100):
        arm.simulate(protocol)
    gc.collect()
    before = rss_kb()
    for _ in range(1000):
        arm.simulate(protocol)
        with pytest.raises(ehtm.InputError):
            arm.simulate({"start_angle_deg": 90})
    gc.collect()
    assert rss_kb() - before < 4096, "RSS grew by more than 4 MB over 1000 runs"


def test_two_threads_give_the_results_of_one():
    arm = ehtm.Arm.from_file(TWO_ARM)
    protocols = []
    for k in range(4):
        with open(TWO_PROTOCOL) as f:
            p = json.load(f)
        p["stimulation"]["BRAC"] = 0.1 + 0.1 * k
        protocols.append(p)
    alone = [arm.simulate(p).angle_deg for p in protocols]
    together = [None] * 4

    def work(k):
        together[k] = arm.simulate(protocols[k]).angle_deg

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(alone, together):
        assert np.array_equal(a, b)


def test_scores_and_equilibria_from_python():
    t = np.linspace(0, 1, 101)
    assert ehtm.mse(t, t * 0 + 2.0, t, t * 0, 0, 1, 0.01) == pytest.approx(4.0)
    assert ehtm.peak_velocity(t, np.sin(2 * np.pi * t), 0, 1) == pytest.approx(1.0, abs=1e-3)
    assert ehtm.settling_time(t, np.exp(-10 * t), 0.0, 0.05, 0, 1) == pytest.approx(
        math.log(20) / 10, abs=0.01)
    eps = ehtm.find_equilibria(ehtm.Arm.from_file(TWO_ARM), [90], starts=1)
    assert eps["all_verified"]
    assert abs(eps["equilibria"][0]["achieved_angle_deg"] - 90) < 0.5
    assert set(eps["equilibria"][0]["stimulation"]) == {"BRAC", "TRLA"}
    ta = ehtm.Arm.from_file(TWO_ARM).torque_angle()
    assert ta["angle_deg"][0] == 0 and ta["angle_deg"][-1] == 150
    assert ehtm.formats().startswith("Every file is JSON")


def test_the_docs_python_example_runs():
    with open(os.path.join(ROOT, "docs", "python.md")) as f:
        text = f.read()
    section = text.split("# From Python\n\n", 1)[1].split("\n\n", 1)[0]
    code = "\n".join(line[4:] for line in section.splitlines())
    cwd = os.getcwd()
    os.chdir(ROOT)  # the example's paths are the repository's
    try:
        names = {}
        exec(compile(code, "docs/python.md", "exec"), names)
    finally:
        os.chdir(cwd)
    assert len(names["run"].angle_deg) == 2001
    assert names["f"]["F_MTU"].shape == (3,)
    assert names["r"].F_MTU[-1] > 0
    with open(os.path.join(ROOT, "experiments/kistemaker2006/protocol.json")) as f:
        rows = len(json.load(f)["controllers"])
    assert len(names["study"].records) == 2 * rows  # every row on both arms


def test_transfer_isometric_and_reflex_match_the_cli():
    two = ehtm.Arm.from_file(TWO_ARM)
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "t.json")
        subprocess.run([BINARY, "transfer", "--from-model", TWO_ARM, "--to-model", TWO_ARM,
                        "--eps", os.path.join(DATA, "two_muscle_eps.json"), "--out", out],
                       check=True, capture_output=True)
        with open(out) as f:
            cli = json.load(f)
    t = ehtm.transfer(two, os.path.join(DATA, "two_muscle_eps.json"), two)
    assert t["equilibria"] == cli["equilibria"]
    assert len(t["angle_error_deg"]) == 3
    with pytest.raises(ehtm.InputError, match="'iteration'"):
        ehtm.transfer(two, os.path.join(DATA, "two_muscle_eps.json"), two, iteration=2)
    runs, f_lock, md = ehtm.isometric(two, end_s=0.8)
    assert [r["muscle_model"] for r in runs] == ["ehtm", "hill3"]
    assert runs[0]["plateau_N_m"] > 0 and f_lock > 10 and "Isometric stability" in md
    with pytest.raises(ehtm.InputError, match="'lock_stiffness_N_m_per_rad' = -1"):
        ehtm.isometric(two, lock_stiffness_N_m_per_rad=-1)
    runs, md = ehtm.reflex(two, thresholds=[0.05])
    assert [r["run"] for r in runs] == ["passive", "omega_5pct"]
    with pytest.raises(ehtm.InputError, match="'tau_s' = 1e-09"):
        ehtm.reflex(two, tau_s=1e-9)


SMALL_STUDY = {
    "start_angle_deg": 60, "target_angles_deg": [90], "switch_times_s": [0.1], "end_time_s": 0.5,
    "source_arm": {"label": "small_a"}, "target_arm": {"label": "small_b"},
    "controllers": ["lambda", {"type": "hybrid_kistemaker", "command": "intermittent",
                               "intermittent": {"levels": [1.5], "hold_s": [0.05]}}],
    "tuning": {"max_evaluations": 15, "per_group_gains": False},
}


def _cached_small_study(folder):
    """A folder whose equilibrium cache holds the fixture equilibria for both arms."""
    os.makedirs(folder)
    for label in ("small_a", "small_b"):
        with open(os.path.join(DATA, "two_muscle_eps.json")) as f, \
                open(os.path.join(folder, label + "_eps.json"), "w") as out:
            out.write(f.read())


def test_tune_gives_the_clis_tuned_protocol():
    two = ehtm.Arm.from_file(TWO_ARM)
    with tempfile.TemporaryDirectory() as d:
        cli_dir, py_dir = os.path.join(d, "cli"), os.path.join(d, "py")
        _cached_small_study(cli_dir)
        _cached_small_study(py_dir)
        protocol = os.path.join(d, "p.json")
        with open(protocol, "w") as f:
            json.dump(SMALL_STUDY, f)
        subprocess.run([BINARY, "tune", "--quiet", "--protocol", protocol, "--source-model",
                        TWO_ARM, "--target-model", TWO_ARM, "--out", cli_dir],
                       check=True, capture_output=True)
        with open(os.path.join(cli_dir, "tuned_protocol.json")) as f:
            cli = json.load(f)
        t = ehtm.tune(SMALL_STUDY, two, two, out_dir=py_dir)
    assert t.protocol == cli
    assert t.evaluations == 2 * 15
    after = [r for r in t.records if r["stage"] == "after" and r["arm"] == "small_a"]
    before = [r for r in t.records if r["stage"] == "before" and r["arm"] == "small_a"]
    assert [r["row"] for r in after] == ["lambda", "intermittent_hybrid_kistemaker"]
    assert all(a["mse_deg2"] <= b["mse_deg2"] for a, b in zip(after, before))
    bad = dict(SMALL_STUDY, tuning={"kp_bounds": [4, 10], "per_group_gains": False})
    with pytest.raises(ehtm.InputError, match="tuning.kp_bounds"):
        ehtm.tune(bad, two, two)


def test_a_runs_report_holds_its_rows_and_bad_arguments_are_input_errors(tmp_path):
    arm = ehtm.Arm.from_file(TWO_ARM)
    run = arm.simulate(TWO_PROTOCOL)
    page = tmp_path / "run.html"
    run.report(page, name="hold")
    text = page.read_text()
    data = text.split('<script type="application/json" id="ehtm-data">', 1)[1]
    doc = json.loads(data.split("</script>", 1)[0])
    row = doc["series"]["rows"][0]
    assert row["name"] == "hold" and row["t_s"][-1] == pytest.approx(run.t[-1])
    assert row["columns"]["angle_deg"][-1] == pytest.approx(run.angle_deg[-1], rel=1e-3)
    assert [p["name"] for p in doc["animation"]["panels"]] == ["hold"]
    for call in (lambda: ehtm.report_runs({}, page),
                 lambda: ehtm.report_runs({"x": 3}, page),
                 lambda: ehtm.report_runs({"x": run}, 7),
                 lambda: run.report(page, frame_step_s=0),
                 lambda: run.report(page, plot_points=2.5),
                 lambda: run.report(tmp_path)):  # a folder is never replaced
        with pytest.raises(ehtm.InputError):
            call()


def test_a_studys_report_holds_every_row_and_its_records(tmp_path):
    arm = ehtm.Arm.from_file(TWO_ARM)
    with open(os.path.join(DATA, "two_muscle_kistemaker.json")) as f:
        protocol = json.load(f)
    protocol["optimisation"] = {"starts": 1}
    study = ehtm.kistemaker(protocol, arm, arm)
    page = tmp_path / "study.html"
    study.report(page)
    data = page.read_text().split('<script type="application/json" id="ehtm-data">', 1)[1]
    doc = json.loads(data.split("</script>", 1)[0])
    names = [p["name"] for p in doc["animation"]["panels"]]
    assert names == list(study.runs) and len(names) == 2 * len(protocol["controllers"])
    table = doc["tables"][0]
    assert len(table["rows"]) == len(study.records)
    mse = table["columns"].index("mse_deg2")
    assert [r[mse] for r in table["rows"]] == [r["mse_deg2"] for r in study.records]
