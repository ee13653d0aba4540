"""ehtm.study: parameter studies on Dask. Every server listens on 127.0.0.1,
is started here and stopped in a finally, by its own PID."""

import concurrent.futures
import contextlib
import csv
import json
import os
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import pytest

import ehtm
from ehtm import study, study_report

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
DATA = os.path.join(ROOT, "tests", "data")
ENV = dict(os.environ)


def fixture_study(tmp_path, name="two_muscle_study.json", **changes):
    """A fixture study file with absolute base paths (so it may live in tmp_path)."""
    with open(os.path.join(DATA, name)) as f:
        s = json.load(f)
    for key in ("arm", "protocol", "equilibria"):
        if key in s["base"]:
            s["base"][key] = os.path.join(DATA, s["base"][key])
    s.update(changes)
    path = tmp_path / ("study_" + name)
    path.write_text(json.dumps(s))
    return str(path)


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


def run_cli(*args, **kw):
    return subprocess.run([sys.executable, "-m", "ehtm.study", *args], env=ENV,
                          capture_output=True, text=True, timeout=120, **kw)


def start_study(study_file, out, **kw):
    """`ehtm-study run` on one worker thread, in a session of its own; the
    caller stops it."""
    return subprocess.Popen([sys.executable, "-m", "ehtm.study", "run", study_file, "--out",
                             str(out), "--workers", "1", "--no-progress"], env=ENV,
                            start_new_session=True, **kw)


def wait_for_rows(p, partial, rows):
    """Until `partial` holds more than `rows` lines (60 s at most, p alive)."""
    deadline = time.monotonic() + 60
    while not (partial.exists() and len(partial.read_text().splitlines()) > rows):
        assert p.poll() is None and time.monotonic() < deadline, "no rows came"
        time.sleep(0.01)


def test_ishigami_indices_are_recovered_within_their_intervals(tmp_path):
    r = study.run_study(os.path.join(DATA, "ishigami_study.json"), str(tmp_path / "out"),
                        workers=2, progress=False, log=lambda line: None)
    known_first, known_total = (0.314, 0.442, 0.0), (0.558, 0.442, 0.244)
    samples = np.array([row[1] for row in r["rows"]])
    outputs = np.array([row[2] for row in r["rows"]])
    for estimator in study.ESTIMATORS:  # the study's default and the others, same runs
        s = dict(r["study"], estimator=estimator)
        ind = study_report.sobol_indices(s, samples, outputs, s["size"])["y"]
        if estimator == r["study"]["estimator"]:
            assert ind == r["indices"]["y"]
        for i in range(3):
            assert ind["first_lo"][i] <= known_first[i] <= ind["first_hi"][i], (estimator, i)
            assert ind["total_lo"][i] <= known_total[i] <= ind["total_hi"][i], (estimator, i)
        # x3 acts only through its interaction with x1, x2 only alone.
        assert ind["first"][2] < 0.1 < ind["total"][2], estimator
        assert abs(ind["first"][1] - ind["total"][1]) < 0.05, estimator
    lines = (tmp_path / "out" / "indices.csv").read_text().splitlines()
    assert lines[0].startswith("output,parameter,first_order") and len(lines) == 4
    assert (tmp_path / "out" / "indices.png").stat().st_size > 1000
    assert "x1" in (tmp_path / "out" / "report.md").read_text()


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@contextlib.contextmanager
def dask_cluster(workers, tls=None):
    """A dask scheduler on 127.0.0.1 with `workers` one-thread workers, over
    TLS with tls = (ca, cert, key); yields its address, stops them all."""
    port = free_port()
    address = f"{'tls' if tls else 'tcp'}://127.0.0.1:{port}"
    security = ["--tls-ca-file", tls[0], "--tls-cert", tls[1], "--tls-key", tls[2]] if tls \
        else []
    listen = ["--protocol", "tls"] if tls else []
    procs = []
    try:
        procs.append(subprocess.Popen(
            [sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
             "--port", str(port), "--no-dashboard"] + listen + security, env=ENV,
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        for _ in range(workers):
            procs.append(subprocess.Popen(
                [sys.executable, "-m", "distributed.cli.dask_worker", address, "--nworkers", "1",
                 "--nthreads", "1", "--host", "127.0.0.1", "--no-dashboard"] + security,
                env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        from distributed import Client
        client_security = study._security(tls) if tls else None
        deadline = time.monotonic() + 60
        while True:  # the scheduler up, then every worker listed
            try:
                with Client(address, timeout=5, security=client_security) as c:
                    c.wait_for_workers(workers, timeout=max(1, deadline - time.monotonic()))
                break
            except OSError:
                assert time.monotonic() < deadline, "the scheduler did not start"
                time.sleep(0.2)
        yield address
    finally:
        for p in procs:
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()


def test_a_real_cluster_on_localhost_gives_the_results_of_a_run_here(tmp_path):
    s = fixture_study(tmp_path)
    local = run_cli("run", s, "--out", str(tmp_path / "local"), "--workers", "1", "--no-progress")
    assert local.returncode == 0, local.stderr
    assert "running on 1 threads here" in local.stderr
    with dask_cluster(2) as address:
        remote = run_cli("run", s, "--out", str(tmp_path / "remote"), "--scheduler", address,
                         "--no-progress")
    assert remote.returncode == 0, remote.stderr
    assert "(2 worker threads)" in remote.stderr
    a, b = read_rows(tmp_path / "local" / "results.csv"), read_rows(tmp_path / "remote" /
                                                                     "results.csv")
    assert len(a) == 33 and a == b


def test_a_killed_study_resumes_with_nothing_lost_or_twice(tmp_path):
    s = fixture_study(tmp_path, size=96, chunk_size=4)
    whole = run_cli("run", s, "--out", str(tmp_path / "whole"), "--workers", "1", "--no-progress")
    assert whole.returncode == 0, whole.stderr
    out = tmp_path / "killed"
    partial = out / "results.csv.part"
    p = start_study(s, out, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        wait_for_rows(p, partial, 9)
        os.kill(p.pid, signal.SIGKILL)  # the client, at once
        p.wait(timeout=10)
    finally:
        try:
            os.killpg(p.pid, signal.SIGKILL)  # and whatever it started
        except ProcessLookupError:
            pass
    assert not (out / "results.csv").exists()  # nothing cut short under the final name
    written = read_rows(partial)
    assert 9 <= len(written) - 1 < 96
    resumed = run_cli("run", s, "--out", str(out), "--workers", "2", "--resume", "--no-progress")
    assert resumed.returncode == 0, resumed.stderr
    assert "resuming:" in resumed.stderr
    rows = read_rows(out / "results.csv")
    ids = [r[0] for r in rows[1:]]
    assert len(ids) == len(set(ids)) == 96
    assert rows == read_rows(tmp_path / "whole" / "results.csv")
    assert not partial.exists()


def test_ctrl_c_ends_a_sensitivity_study_with_130_and_its_rows_kept(tmp_path):
    # OpenTURNS (the design) installs a SIGINT handler of its own that aborted.
    s = fixture_study(tmp_path, method="sensitivity", size=256, chunk_size=2)
    out = tmp_path / "out"
    partial = out / "results.csv.part"
    p = start_study(s, out, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        wait_for_rows(p, partial, 3)
        os.kill(p.pid, signal.SIGINT)
        _, err = p.communicate(timeout=30)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
    assert p.returncode == 130, err
    assert "interrupted" in err and "results.csv.part" in err
    assert len(read_rows(partial)) > 3 and not (out / "results.csv").exists()


def test_a_failed_sample_is_recorded_and_the_study_goes_on(tmp_path):
    s = fixture_study(tmp_path, method="grid", parameters=[
        {"name": "l_SEE0", "path": "muscles.BRAC.l_SEE0", "mode": "scale", "range": [1.0, 3.0],
         "levels": 2, "unit": "-"}])
    with open(s) as f:
        spec = json.load(f)
    for key in ("size", "quick_size", "sampler"):
        spec.pop(key)
    with open(s, "w") as f:
        json.dump(spec, f)
    r = run_cli("run", s, "--out", str(tmp_path / "out"), "--workers", "1", "--no-progress")
    assert r.returncode == 0, r.stderr
    rows = read_rows(tmp_path / "out" / "results.csv")
    assert rows[1][-1] == "" and float(rows[1][2]) > 0
    assert "slack" in rows[2][-1] and rows[2][2] == ""  # no output, the error instead
    assert "1 failed" in r.stdout


@pytest.mark.parametrize("change, field", [
    ({"method": "anneal"}, "'method'"),
    ({"outputs": ["speed"]}, "speed"),
    ({"parameters": [{"name": "k", "path": "muscles.*.stiffness", "range": [1, 2],
                      "unit": "-"}]}, "'path'"),
    ({"parameters": [{"name": "k", "path": "row.kp", "range": [3, 2], "unit": "-"}]}, "'range'"),
    ({"parameters": [{"name": "k", "path": "row.kp", "range": [1, 2]}]}, "'unit'"),
    ({"size": 0}, "'size'"),
    ({"seed": -1}, "'seed'"),
    ({"chunksize": 4}, "chunksize"),
])
def test_a_malformed_study_is_an_input_error_before_any_worker(tmp_path, change, field):
    s = fixture_study(tmp_path, **change)
    lines = []
    with pytest.raises(ehtm.InputError, match=field) as e:
        study.run_study(s, str(tmp_path / "out"), workers=1, progress=False, log=lines.append)
    assert s in str(e.value)
    assert not any("running on" in line for line in lines)
    if change.get("method") == "anneal":  # the command line says the same, exit 2
        r = run_cli("run", s, "--out", str(tmp_path / "cli"))
        assert r.returncode == 2 and field.strip("'") in r.stderr


def _declared_checks(section):
    return [(f[0], f[3]) for f in study.FIELDS[section][1] if len(f) == 5]


def _outside(check):
    """A value the check refuses: past its upper bound, no choice, or not a string."""
    if isinstance(check, study.Choice):
        return "nonsense"
    if isinstance(check, study.Str):
        return 42
    return check.hi if check.open_hi else check.hi + 1


@pytest.mark.parametrize("key, check", _declared_checks("Study file"))
def test_each_declared_field_is_checked_as_its_format_row_says(tmp_path, key, check):
    # The format's one declaration (FIELDS) is what the reader checks: a value
    # outside the documented range or choices is an InputError naming the field.
    with pytest.raises(ehtm.InputError, match=f"'{key}'"):
        study.read_study(fixture_study(tmp_path, **{key: _outside(check)}))


@pytest.mark.parametrize("key, check", _declared_checks("Study file: parameter"))
def test_each_declared_parameter_field_is_checked_as_its_format_row_says(tmp_path, key,
                                                                          check):
    with open(os.path.join(DATA, "two_muscle_study.json")) as f:
        params = json.load(f)["parameters"]
    params[0][key] = _outside(check)
    with pytest.raises(ehtm.InputError, match=f"parameters\\[0\\].*'{key}'"):
        study.read_study(fixture_study(tmp_path, parameters=params))


def test_a_cluster_over_tls_gives_the_results_of_a_run_here(tmp_path):
    certs = tmp_path / "certs"
    certs.mkdir()
    ca, ca_key, key, cert = (str(certs / n) for n in ("ca.pem", "ca.key", "key.pem", "cert.pem"))
    openssl = ["openssl"]
    subprocess.run(openssl + ["req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", ca_key,
                              "-out", ca, "-days", "2", "-subj", "/CN=ehtm test CA"],
                   check=True, capture_output=True)
    csr = str(certs / "req.csr")
    subprocess.run(openssl + ["req", "-newkey", "rsa:2048", "-nodes", "-keyout", key, "-out",
                              csr, "-subj", "/CN=127.0.0.1"], check=True, capture_output=True)
    ext = certs / "ext.cnf"
    ext.write_text("subjectAltName=IP:127.0.0.1\n")
    subprocess.run(openssl + ["x509", "-req", "-in", csr, "-CA", ca, "-CAkey", ca_key,
                              "-CAcreateserial", "-out", cert, "-days", "2", "-extfile",
                              str(ext)], check=True, capture_output=True)
    s = fixture_study(tmp_path, size=8)
    plain = run_cli("run", s, "--out", str(tmp_path / "plain"), "--workers", "1", "--no-progress")
    tls_options = ["--tls-ca-file", ca, "--tls-cert", cert, "--tls-key", key]
    with dask_cluster(1, tls=(ca, cert, key)) as address:
        assert address.startswith("tls://")
        tls = run_cli("run", s, "--out", str(tmp_path / "tls"), "--scheduler", address,
                      "--no-progress", *tls_options)
        # Without its certificates the study does not try, an input error.
        bare = run_cli("run", s, "--out", str(tmp_path / "bare"), "--scheduler", address,
                       "--no-progress")
    assert plain.returncode == 0 and tls.returncode == 0, tls.stderr
    assert read_rows(tmp_path / "plain" / "results.csv") == read_rows(tmp_path / "tls" /
                                                                      "results.csv")
    assert bare.returncode == 2 and "needs --tls-ca-file" in bare.stderr, bare.stderr
    half = run_cli("run", s, "--out", str(tmp_path / "half"), "--tls-ca-file", ca)
    assert half.returncode == 2 and "go together" in half.stderr
    here = run_cli("run", s, "--out", str(tmp_path / "here"), *tls_options)
    assert here.returncode == 2 and "only with --scheduler" in here.stderr


def test_the_docs_study_format_is_the_declared_one():
    with open(os.path.join(ROOT, "docs", "studies.md")) as f:
        text = f.read()
    begin, end = "<!-- ehtm-study format: begin -->\n", "<!-- ehtm-study format: end -->"
    assert begin in text, "docs/studies.md has no study format section"
    section = text.split(begin, 1)[1].split(end, 1)[0]
    assert section == study.format_markdown(), "docs out of date: scripts/update_formats.sh"


def test_a_simulate_base_varies_the_model_and_the_protocol_by_path(tmp_path):
    spec = {"base": {"kind": "simulate", "arm": os.path.join(DATA, "two_muscle_arm.json"),
                     "protocol": os.path.join(DATA, "two_muscle_protocol.json")},
            "parameters": [
                {"name": "F_max_BRAC", "path": "muscles.BRAC.F_max", "mode": "scale",
                 "range": [0.5, 1.5], "levels": 3, "unit": "-"},
                {"name": "kp", "path": "protocol.controllers.TRLA.kp", "range": [1, 5],
                 "levels": 2, "unit": "-"}],
            "outputs": ["final_angle_deg", "peak_muscle_force_N"], "method": "grid"}
    path = tmp_path / "simulate.json"
    path.write_text(json.dumps(spec))
    r = study.run_study(str(path), str(tmp_path / "out"), workers=1, progress=False,
                        log=lambda line: None)
    rows = {tuple(row[1]): row[2] for row in r["rows"]}
    assert len(rows) == 6 and r["failed"] == 0
    # Each sample is the run of its own inputs, as Arm.simulate gives it.
    with open(os.path.join(DATA, "two_muscle_arm.json")) as f:
        model = json.load(f)
    brac = next(m for m in model["muscles"] if m["id"] == "BRAC")
    brac["params"]["F_max"] *= 1.5
    with open(os.path.join(DATA, "two_muscle_protocol.json")) as f:
        protocol = json.load(f)
    protocol["controllers"]["TRLA"]["kp"] = 5.0
    run = ehtm.Arm(model).simulate(protocol)
    assert rows[(1.5, 5.0)][0] == run.angle_deg[-1]
    # A stronger flexor pulls further and harder.
    assert rows[(1.5, 1.0)][0] > rows[(0.5, 1.0)][0]
    assert rows[(1.5, 1.0)][1] > rows[(0.5, 1.0)][1]


@pytest.mark.parametrize("parameter, names", [
    ({"name": "typo", "path": "protocol.delay_sx", "range": [0, 0.02], "unit": "s"},
     "'typo', path protocol.delay_sx"),
    ({"name": "gain", "path": "row.kq", "range": [1, 2], "unit": "-"}, "row.kq"),
    ({"name": "who", "path": "muscles.NOBODY.dW_des", "range": [0.4, 0.5], "unit": "-"},
     "NOBODY"),
    # A path that reads, to a value its field refuses: from the protocol's
    # table, and from the run's own check of its variation (kistemaker_check).
    ({"name": "late", "path": "protocol.delay_s", "range": [-0.02, -0.01], "unit": "s"},
     "'late', path protocol.delay_s.*delay_s"),
    ({"name": "pre", "path": "stimulation_scale", "range": [-2, -1], "unit": "-"},
     "'pre', path stimulation_scale.*stimulation_scale"),
])
def test_a_path_that_names_no_field_is_refused_naming_it_before_any_worker(tmp_path, parameter,
                                                                           names):
    s = fixture_study(tmp_path, parameters=[parameter])
    lines = []
    with pytest.raises(ehtm.InputError, match=names):
        study.run_study(s, str(tmp_path / "out"), workers=1, progress=False, log=lines.append)
    assert not any("running on" in line for line in lines)


@pytest.mark.parametrize("change, message", [
    ({"method": "grid", "size": None,
      "parameters": [{"name": f"p{i}", "path": "row.kp", "range": [1, 2], "unit": "-",
                      "levels": 1000} for i in range(5)]}, "more than a study may have"),
    ({"parameters": [{"name": "k", "path": "row.kp", "range": [-1e308, 1e308], "unit": "-"}]},
     "width is not a finite number"),
])
def test_absurd_designs_are_refused_up_front(tmp_path, change, message):
    s = fixture_study(tmp_path, **change)
    spec = json.loads(open(s).read())
    spec = {k: v for k, v in spec.items() if v is not None}
    for key in ("size", "quick_size", "sampler") if change.get("method") == "grid" else ():
        spec.pop(key, None)
    open(s, "w").write(json.dumps(spec))
    with pytest.raises(ehtm.InputError, match=message):
        study.run_study(s, str(tmp_path / "out"), workers=1, progress=False, log=lambda _: None)


def test_malformed_study_files_and_outputs_are_input_errors(tmp_path):
    deep = tmp_path / "deep.json"
    deep.write_text("[" * 100000 + "]" * 100000)
    with pytest.raises(ehtm.InputError, match="nested too deeply"):
        study.read_study(str(deep))
    twice = tmp_path / "twice.json"
    twice.write_text('{"method": "grid", "method": "sample"}')
    with pytest.raises(ehtm.InputError, match="'method' is given twice"):
        study.read_study(str(twice))
    with pytest.raises(ehtm.InputError, match="is a folder"):
        study.read_study(str(tmp_path))
    s = fixture_study(tmp_path)
    a_file = tmp_path / "a_file"
    a_file.write_text("x")
    with pytest.raises(ehtm.InputError, match="is a file, not a folder"):
        study.run_study(s, str(a_file), workers=1, progress=False, log=lambda _: None)
    r = run_cli("run", s, "--out", str(a_file))
    assert r.returncode == 2 and "is a file" in r.stderr
    # A damaged partial file is named, not a traceback.
    out = tmp_path / "damaged"
    out.mkdir()
    header = ",".join(study._header(study.read_study(s)))
    (out / "results.csv.part").write_text(header + "\n0,abc,1,1,x,x,x,x,\n")
    with pytest.raises(ehtm.InputError, match="line 2 is not a row of this study"):
        study.run_study(s, str(out), workers=1, progress=False, resume=True, log=lambda _: None)


def test_an_output_the_base_does_not_give_is_a_bug_not_a_row_of_errors():
    with pytest.raises(RuntimeError, match="no output nope"):
        study.evaluate([0.1, 0.2, 0.3], [], ["nope"], {"kind": "ishigami"})


def test_a_study_killed_before_its_header_reached_the_disk_resumes(tmp_path):
    s = fixture_study(tmp_path, name="ishigami_study.json")
    out = tmp_path / "out"
    out.mkdir()
    (out / "results.csv.part").write_text("")  # a kill before the first flush
    r = study.run_study(s, str(out), workers=1, quick=True, resume=True, progress=False,
                        log=lambda _: None)
    assert r["failed"] == 0 and len(r["rows"]) == len(r["samples"])


def test_ctrl_c_reaches_the_base_equilibria_searched_on_another_thread(tmp_path):
    # A study searches the base's equilibria on a thread while its main
    # thread draws the design; on Ctrl-C the main thread asks the C++ to stop.
    with open(os.path.join(ROOT, "models", "viva_female_arm.json")) as f:
        arm = ehtm.Arm(json.load(f))
    protocol = os.path.join(ROOT, "experiments", "kistemaker2006", "protocol.json")
    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        search = pool.submit(ehtm._ehtm.kistemaker_equilibria, protocol, arm._model,
                             str(tmp_path), 2)
        time.sleep(0.15)  # the search takes about 0.6 s here
        ehtm._ehtm.request_interrupt()
        with pytest.raises(KeyboardInterrupt):
            search.result(timeout=60)
    assert not any(name.endswith("eps.json") for name in os.listdir(tmp_path))


@pytest.mark.parametrize("name_length", [3, 14, 120])
def test_the_indices_figure_fits_any_parameter_name(tmp_path, name_length):
    """The figure's margins come from its labels' own extents: a long
    parameter name grows its rows (each plot keeps its height) rather than
    leaving no room."""
    from matplotlib.image import imread
    names = [("p%d" % i).ljust(name_length, "x") for i in range(4)]
    v = [0.1, 0.4, 0.2, 0.3]
    ind = {k: v for k in ("first", "total")}
    ind.update({k + "_lo": [x - 0.05 for x in v] for k in ("first", "total")})
    ind.update({k + "_hi": [x + 0.05 for x in v] for k in ("first", "total")})
    path = str(tmp_path / "indices.png")
    study_report._plot({"y1": ind, "y2": ind, "broken": {"error": "constant"}}, names, path)
    image = imread(path)
    height_in = image.shape[0] / 110
    assert height_in >= 2 * 2.6 - 0.01  # two plots; the output with an error has none
    if name_length == 120:
        assert height_in > 2 * 2.6 + 1  # the rows grew for the long names
    assert not os.path.exists(path + ".part.png")
