"""ehtm: the extended Hill-type muscle (EHTM) and its internal controllers on a
Simbody elbow, from Python.

The same C++ library as the `ehtm` command line: every input (a file path or a
dict) is read and validated through the formats' own field tables, so the
field names, defaults, ranges and error messages are the CLI's
(`ehtm.formats()` prints them), and the numbers are the CLI's, bit for bit.
SI units; degrees only where a name ends in _deg. The GIL is released while
C++ runs, so simulations in several Python threads use several cores.

    import ehtm
    arm = ehtm.Arm.from_file("models/viva_female_arm.json")
    run = arm.simulate("experiments/examples/flexion_step.json")
    run.angle_deg, run.muscles["BRAC"].F_MTU      # numpy arrays
"""

import math
import os

import numpy as np

from . import _ehtm
from ._ehtm import InputError  # a ValueError: bad input, named by file or key and field

__all__ = [
    "Arm", "InputError", "Model", "ModelRun", "Muscle", "MuscleRun", "Reach", "Run", "SimulationError",
    "find_equilibria",
    "formats", "isometric", "kistemaker", "mse", "muscle_columns", "peak_velocity", "reflex",
    "settling_time",
    "simulate_muscle", "transfer", "tune", "Tuning",
]


class SimulationError(RuntimeError):
    """A simulation that failed part way: `time_s` when, `reason` why, and
    `run` the rows up to then (as a successful run would have them; None
    where the call returns no run, as the studies and the optimiser)."""

    def __init__(self, reason, time_s, run=None):
        super().__init__(reason)
        self.reason = reason
        self.time_s = time_s
        self.run = run


def formats():
    """Every input format's field table (Markdown), as `ehtm formats` prints it."""
    return _ehtm.formats()


# The arguments' gate: a wrong type is an InputError naming the argument, as
# a bad value in a file is, never a TypeError or AttributeError from inside.

def _got(value):
    """What a wrong argument was, for the message: its type and value."""
    return f"{type(value).__name__} {repr(value)[:60]}"


def _path_or_dict(value, what):
    """A path (str or path-like) or a dict, as the C++ readers take it."""
    if isinstance(value, (str, dict)):
        return value
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    raise InputError(f"{what}: expected a file path or a dict, got a {_got(value)}")


def _number(value, what, integer=False):
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise InputError(f"{what}: expected a number, got a {_got(value)}")
    if integer and value != int(value):
        raise InputError(f"{what}: expected a whole number, got {value}")
    if not math.isfinite(value):
        raise InputError(f"{what}: {value} is not finite (a finite number is needed)")
    return int(value) if integer else float(value)


def _numbers(values, what):
    try:
        return [_number(v, what) for v in values]
    except TypeError:
        raise InputError(f"{what}: expected a sequence of numbers, got a {_got(values)}") from None


def _threads(value):
    n = _number(value, "threads", integer=True)
    if n < 1 or n > 256:
        raise InputError(f"threads: {n} is outside the allowed range [1, 256]")
    return n


def _out_dir(value):
    """An output folder: a path, or None / "" for none."""
    if value is None:
        return ""
    if isinstance(value, (str, os.PathLike)):
        return os.fspath(value)
    raise InputError(f"out_dir: expected a folder path or None, got a {_got(value)}")


def _model_of(value, cls, what):
    """The C++ model of an Arm or a Muscle argument."""
    if isinstance(value, cls):
        return value._model
    raise InputError(f"{what}: expected an ehtm.{cls.__name__}, got a {_got(value)}")


def _settings(value, what):
    if not isinstance(value, dict):
        raise InputError(f"{what}: expected a dict of settings, got a {_got(value)}")
    return value


def muscle_columns():
    """The per-muscle columns of an arm run, in file order (the C++ table's)."""
    return list(_ehtm.muscle_columns())


class _Series:
    """Columns of a time series as numpy arrays, in the C++ library's order."""

    def __init__(self, result):
        self._columns = result["columns"]
        self.columns = list(result["order"])
        self.steps = result["steps"]
        self.realizations = result["realizations"]
        # The error control's accuracy the run used: the protocol's, or the
        # default for a run with or without a delayed feedback.
        self.accuracy = result["accuracy"]
        self.wall_time_s = result["wall_time_s"]  # the integration's own
        self.cpp_call_s = result.get("cpp_call_s")  # the whole C++ call (set-up included)

    def __getitem__(self, name):
        return self._columns[name]

    def to_pandas(self):
        """A pandas DataFrame of every column (pandas must be installed)."""
        import pandas
        return pandas.DataFrame({c: self._columns[c] for c in self.columns})


def _checked(result, make):
    run = make(result)
    if result["failed"]:
        raise SimulationError(result["failure"], result["time_s"], run)
    return run


class MuscleSeries:
    """One muscle's columns of an arm run as attributes: `muscle_columns()`
    (stim and its sources [-], q [-], l_CE [m], v_CE [m/s], l_MTU [m], F_MTU [N];
    the Input formats' "Arm run columns")."""

    def __init__(self, series, muscle_id):
        prefix = muscle_id + "_"
        for c in series.columns:
            if c.startswith(prefix):
                setattr(self, c[len(prefix):], series[c])


class Run(_Series):
    """An arm run: t [s], angle_deg, omega_deg_s and muscles[id] (MuscleSeries)."""

    def __init__(self, result, muscle_ids, arm=None):
        super().__init__(result)
        self._result = result
        self._arm = arm  # the C++ ArmModel it ran on, for its report
        self.t = self["t"]
        self.angle_deg = self["angle_deg"]
        self.omega_deg_s = self["omega_deg_s"]
        self.muscles = {m: MuscleSeries(self, m) for m in muscle_ids}

    def report(self, path, name="run", frame_step_s=0.05, plot_points=400):
        """Writes a self-contained report page (HTML, as `ehtm report`): the
        arm moving and the signals over time."""
        report_runs({name: self}, path, frame_step_s=frame_step_s, plot_points=plot_points)


def report_runs(runs, path, title=None, frame_step_s=0.05, plot_points=400, table=None):
    """Writes one report page (HTML, as `ehtm report`) of several Runs side by
    side: `runs` a dict name -> Run (each from Arm.simulate or a Study);
    `table` an optional list of dicts shown as a sortable table."""
    if not isinstance(runs, dict) or not runs:
        raise InputError(f"report_runs: runs: expected a non-empty dict of name -> Run, got a "
                         f"{_got(runs)}")
    for name, run in runs.items():
        if not isinstance(name, str) or not isinstance(run, Run) or run._arm is None:
            raise InputError(f"report_runs: runs[{name!r}]: expected a Run from Arm.simulate or "
                             f"a Study, got a {_got(run)}")
    if not isinstance(path, (str, os.PathLike)):
        raise InputError(f"report_runs: path: expected a file path, got a {_got(path)}")
    step = _number(frame_step_s, "report_runs: frame_step_s")
    if not 0.001 <= step <= 1.0:
        raise InputError(f"report_runs: frame_step_s = {step!r} is outside [0.001, 1] s")
    points = _number(plot_points, "report_runs: plot_points", integer=True)
    if not 10 <= points <= 100000:
        raise InputError(f"report_runs: plot_points = {points!r} is outside [10, 100000]")
    extra = {"title": title or ", ".join(runs), "subtitle": "ehtm (Python) runs"}
    if table:
        columns = list(table[0])
        extra["tables"] = [{"title": "Scores", "columns": columns,
                            "rows": [[_cell(r.get(c)) for c in columns] for r in table]}]
    _ehtm.write_runs_report([(n, r._arm, r._result) for n, r in runs.items()], os.fspath(path),
                            extra, step, points)


def _cell(value):
    """A table cell: numbers (finite), text, or empty."""
    if isinstance(value, (list, tuple)):
        return ", ".join(str(_cell(v)) for v in value)
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


class MuscleRun(_Series):
    """A single-muscle run: the columns of `ehtm muscle` as attributes."""

    def __init__(self, result):
        super().__init__(result)
        for c in self.columns:
            setattr(self, c, self[c])


class _Model:
    """A C++ model read from a file or a dict through its format's table."""

    _cpp = None  # the C++ class
    _format = ""  # the file format, for messages

    def __init__(self, value):
        if isinstance(value, self._cpp):
            self._model = value
        elif isinstance(value, dict):
            self._model = self._cpp.from_source(value)
        else:
            raise InputError(f"{type(self).__name__}: expected a dict of the {self._format}'s "
                             "fields, got a " + type(value).__name__)

    @classmethod
    def from_file(cls, path):
        if not isinstance(path, (str, os.PathLike)):
            raise InputError(f"{cls.__name__}.from_file: expected a file path, got a {_got(path)}")
        return cls(cls._cpp.from_source(os.fspath(path)))


class Muscle(_Model):
    """One muscle-tendon unit: `Muscle(dict)` with the muscle file's fields
    (F_max, l_CEopt, l_SEE0 required; Table 1 defaults), or
    `Muscle.from_file(path)`."""

    _cpp = _ehtm.MuscleModel
    _format = "muscle file"

    def to_dict(self):
        """Every parameter, defaults included (reads back to the same muscle)."""
        return self._model.to_dict()

    def forces(self, l_CE, l_MTU, v_MTU, q):
        """The contraction dynamics (Eqs. B11-B13), vectorised: numpy arrays
        v_CE [m/s], F_isom [-], F_CE, F_PEE, F_SEE, F_SDE, F_MTU [N], with the
        arguments' broadcast shape."""
        try:
            arrays = np.broadcast_arrays(
                *(np.asarray(x, dtype=float) for x in (l_CE, l_MTU, v_MTU, q)))
        except (TypeError, ValueError) as e:
            raise InputError("Muscle.forces: l_CE, l_MTU, v_MTU and q must be numbers or "
                             "arrays that broadcast to one shape (" + str(e) + ")") from None
        shape = arrays[0].shape
        out = self._model.forces(*(np.ascontiguousarray(a).ravel() for a in arrays))
        return {k: v.reshape(shape) for k, v in out.items()}

    def contraction_velocity(self, l_CE, l_MTU, v_MTU, q):
        """v_CE [m/s] (the root of the force balance), vectorised."""
        return self.forces(l_CE, l_MTU, v_MTU, q)["v_CE"]


def simulate_muscle(muscle, l_mtu, stim=0.0, duration=1.0, dt_out=0.001, integrator=None):
    """One MTU at a prescribed length, as `ehtm muscle`: `l_mtu` [m] and `stim`
    [-] are numbers, "t:v,..." strings or lists of (t, value) pairs. Returns a
    MuscleRun with the CSV's columns."""
    settings = {"l_MTU_m": l_mtu, "stim": stim, "duration_s": duration, "dt_out_s": dt_out}
    if integrator is not None:
        settings["integrator"] = integrator
    model = muscle._model if isinstance(muscle, Muscle) else Muscle(muscle)._model
    return _checked(_ehtm.simulate_muscle(model, settings), MuscleRun)


class Arm(_Model):
    """The elbow with its muscles: `Arm(dict)` with the arm model file's fields,
    or `Arm.from_file(path)`."""

    _cpp = _ehtm.ArmModel
    _format = "arm model"

    @property
    def name(self):
        return self._model.name

    @property
    def muscle_ids(self):
        return list(self._model.muscle_ids)

    def simulate(self, protocol):
        """Runs a protocol (a path or a dict with the protocol file's fields);
        returns a Run with the rows of `ehtm simulate`. SimulationError (with
        the partial run) if it fails part way."""
        ids = self.muscle_ids
        return _checked(self._model.simulate(_path_or_dict(protocol, "Arm.simulate: protocol")),
                        lambda r: Run(r, ids, self._model))

    def torque_angle(self):
        """Isometric torque at full activation over 0-150 deg: numpy arrays
        angle_deg, flexor_torque_N_m, extensor_torque_N_m."""
        return self._model.torque_angle()


class ModelRun(_Series):
    """A run of an OpenSim model: t [s], coordinates[name] and speeds[name]
    (degrees and deg/s for rotations, metres and m/s for translations, as the
    CSV's <name>_deg / <name>_m columns) and muscles[name] (MuscleSeries)."""

    def __init__(self, result, model):
        super().__init__(result)
        self.t = self["t"]
        self.coordinates, self.speeds = {}, {}
        for c in model.coordinates:
            unit = "_deg" if c["kind"] == "rotational" else "_m"
            self.coordinates[c["name"]] = self[c["name"] + unit]
            self.speeds[c["name"]] = self[c["name"] + unit + "_s"]
        self.muscles = {m: MuscleSeries(self, m) for m in model.muscle_names}


class Model:
    """A multibody model read from a file: `Model.from_file("arm26.osim")`
    reads an OpenSim model (4.x or 3.x; its muscles as EHTMs, with
    MODEL.ehtm.json's overrides beside it); the bundled elbow format (arm
    model JSON) reads as the same kind of model, its one coordinate "elbow".
    The elbow's own protocols, equilibria and studies take an `Arm`
    (`Arm.from_file`)."""

    def __init__(self, cpp):
        if not isinstance(cpp, _ehtm.MultibodyModel):
            raise InputError("Model: use Model.from_file(path)")
        self._model = cpp

    @classmethod
    def from_file(cls, path):
        if not isinstance(path, (str, os.PathLike)):
            raise InputError(f"Model.from_file: expected a file path, got a {_got(path)}")
        return cls(_ehtm.MultibodyModel.from_file(os.fspath(path)))

    @property
    def source(self):
        return self._model.source

    @property
    def coordinates(self):
        """Each coordinate as a dict: name, kind ("rotational" or
        "translational"), default and range (radians or metres), locked."""
        return self._model.coordinates

    @property
    def muscle_names(self):
        return list(self._model.muscle_names)

    def geometry(self, postures):
        """Lengths and moment arms, as `ehtm geometry`: `postures` a dict of
        coordinate name -> values (radians or metres; the others at their
        default) or an array with a column per coordinate in the model's
        order. Returns a dict of numpy arrays: the coordinates, then
        <muscle>_l_MTU_m and <muscle>_r_<coordinate>_m (r = -dl_MTU/dq)."""
        names = [c["name"] for c in self.coordinates]
        if isinstance(postures, dict):
            unknown = [k for k in postures if k not in names]
            if unknown:
                raise InputError(f"Model.geometry: postures: {unknown[0]!r} is not a coordinate "
                                 f"of {self.source} (coordinates: {', '.join(names)})")
            try:
                columns = {k: np.atleast_1d(np.asarray(v, dtype=float)) for k, v in postures.items()}
                n = np.broadcast_shapes(*(c.shape for c in columns.values())) if columns else (1,)
            except (TypeError, ValueError) as e:
                raise InputError("Model.geometry: postures: each value must be a number or a "
                                 "1-d array of one length (" + str(e) + ")") from None
            if len(n) != 1:
                raise InputError("Model.geometry: postures: each value must be a number or a "
                                 "1-d array")
            q = np.empty((n[0], len(names)))
            for j, c in enumerate(self.coordinates):
                q[:, j] = np.broadcast_to(columns[c["name"]], n) if c["name"] in columns else \
                    c["default"]
        else:
            try:
                q = np.asarray(postures, dtype=float)
            except (TypeError, ValueError) as e:
                raise InputError(f"Model.geometry: postures: expected numbers ({e})") from None
            if q.ndim != 2 or q.shape[1] != len(names):
                raise InputError(f"Model.geometry: postures: expected an array of shape (n, "
                                 f"{len(names)}) or a dict, got shape {q.shape}")
        return self._model.geometry(np.ascontiguousarray(q))

    def find_equilibria(self, postures, threads=2, **options):
        """Equilibrium points over postures (as `ehtm optimise --postures`):
        `postures` a list of dicts (every free coordinate by name, degrees for
        a rotation, metres for a translation) or a path to such a JSON list;
        the optimisation's fields as keyword arguments (criterion="stiffness",
        seed=1, starts=6, t1_s=1, gravity=False, ...). Returns the equilibrium
        file's content as a dict (plus all_verified and evaluations)."""
        if isinstance(postures, tuple):
            postures = list(postures)
        if not isinstance(postures, list):
            postures = _path_or_dict(postures, "Model.find_equilibria: postures")
        return self._model.find_equilibria(postures, options, _threads(threads))

    def reach(self, protocol, out_dir="", threads=2):
        """The reach study of `ehtm reach` on this model: `protocol` a path
        or a dict with the reach protocol's fields; `out_dir` (optional)
        receives the same files as the CLI. Returns a Reach."""
        records, runs, reference, eps, markdown = self._model.reach(
            _path_or_dict(protocol, "Model.reach: protocol"), _out_dir(out_dir),
            _threads(threads))
        return Reach(records, runs, reference, eps, markdown)

    def simulate(self, protocol):
        """Runs a model protocol (a path or a dict with its fields, as
        `ehtm simulate --model MODEL.osim`); returns a ModelRun.
        SimulationError (with the partial run) if it fails part way."""
        return _checked(self._model.simulate(_path_or_dict(protocol, "Model.simulate: protocol")),
                        lambda r: ModelRun(r, self))


class Reach:
    """The reach study's results: `records` (one dict per controller row:
    the table's columns), `runs[row]` and `reference` (dicts of numpy arrays:
    t and each free coordinate's <name>_deg, and the rows' <name>_deg_s),
    `equilibria` (the equilibrium file's content) and `markdown`
    (table.md)."""

    def __init__(self, records, runs, reference, equilibria, markdown):
        import numpy as np
        self.records = records
        self.runs = {k: {c: np.asarray(v) for c, v in run.items()} for k, run in runs.items()}
        self.reference = {c: np.asarray(v) for c, v in reference.items()}
        self.equilibria = equilibria
        self.markdown = markdown

    def to_pandas(self):
        import pandas
        return pandas.DataFrame(self.records)


def find_equilibria(arm, angles_deg, threads=2, **options):
    """Equilibrium points (as `ehtm optimise`): the optimisation's fields as
    keyword arguments (criterion="stiffness", seed=1, starts=6, t1_s=1, ...).
    Returns the equilibrium file's content as a dict (plus all_verified and
    evaluations)."""
    return _ehtm.find_equilibria(_model_of(arm, Arm, "find_equilibria: arm"),
                                 _numbers(angles_deg, "find_equilibria: angles_deg"), options,
                                 _threads(threads))


def transfer(source, equilibria, target, **settings):
    """Transfers equilibria (a path or a dict: the equilibrium file) from one
    Arm to another, as `ehtm transfer` (iterations=3, kp, kd_s, delay_s,
    integrator). Returns the target's equilibrium file as a dict, with
    angle_error_deg per iteration and equilibrium."""
    return _ehtm.transfer(_model_of(source, Arm, "transfer: source"),
                          _path_or_dict(equilibria, "transfer: equilibria"),
                          _model_of(target, Arm, "transfer: target"), settings)


def isometric(arm, out_dir="", **settings):
    """The isometric stability test of `ehtm isometric` (the Isometric
    settings' fields as keyword arguments). Returns (runs, lock frequency
    [Hz], markdown): one dict per muscle model with t, reaction_torque_N_m
    and the measures of calm."""
    return _ehtm.isometric(_model_of(arm, Arm, "isometric: arm"), settings, _out_dir(out_dir))


def reflex(arm, out_dir="", **settings):
    """The stretch-reflex test of `ehtm reflex` (the Reflex settings' fields
    as keyword arguments). Returns (runs, markdown): one dict per run with t,
    angle_deg and the falls."""
    return _ehtm.reflex(_model_of(arm, Arm, "reflex: arm"), settings, _out_dir(out_dir))


class Study:
    """The Kistemaker study's results: `records` (one dict per arm and
    controller: mse_deg2, paper_mse_deg2, peak_velocity_deg_s and
    settling_time_s per step), `runs[label_controller]` (Runs) and `markdown`
    (table.md)."""

    def __init__(self, records, runs, markdown, arms=None):
        self.records = records
        arms = arms or {}
        self.runs = {k: Run(v, _ids_of(v), arms.get(k)) for k, v in runs.items()}
        self.markdown = markdown

    def to_pandas(self):
        import pandas
        return pandas.DataFrame(self.records)

    def report(self, path, frame_step_s=0.05, plot_points=400):
        """Writes the study's report page (HTML): every row's arm moving and
        its signals, and the records as a table."""
        report_runs(self.runs, path, title="Kistemaker study", frame_step_s=frame_step_s,
                    plot_points=plot_points, table=self.records)


def _ids_of(result):
    """The muscle ids of a run's columns, in their order (by its last muscle column)."""
    last = "_" + _ehtm.muscle_columns(True)[-1]
    return [c[: -len(last)] for c in result["order"] if c.endswith(last)]


def kistemaker(protocol, source, target, out_dir="", reoptimise=False, threads=2):
    """The Kistemaker et al. (2006) study of `ehtm kistemaker` on two Arms:
    `protocol` a path or a dict with the Kistemaker protocol's fields;
    `out_dir` (optional) receives the same files as the CLI and caches the
    equilibria. Returns a Study."""
    source_model = _model_of(source, Arm, "kistemaker: source")
    target_model = _model_of(target, Arm, "kistemaker: target")
    records, runs, markdown = _ehtm.kistemaker(
        _path_or_dict(protocol, "kistemaker: protocol"), source_model, target_model,
        _out_dir(out_dir), bool(reoptimise), _threads(threads))
    # Runs are keyed "<arm label>_<row>", source rows first, as the records.
    arms = {f"{r['arm']}_{r['controller']}": source_model if r["arm"] == records[0]["arm"]
            else target_model for r in records}
    return Study(records, runs, markdown, arms)


class Tuning:
    """The result of `tune`: `records` (one dict per tuned row, arm and stage
    "before" or "after": mse_deg2, peak_velocity_deg_s and settling_time_s per
    step), `protocol` (the Kistemaker protocol with the tuned rows, a dict
    that `kistemaker` takes), `evaluations`, `wall_time_s` and `markdown`
    (tuning.md)."""

    def __init__(self, records, protocol, evaluations, wall_time_s, markdown):
        self.records = records
        self.protocol = protocol
        self.evaluations = evaluations
        self.wall_time_s = wall_time_s
        self.markdown = markdown

    def to_pandas(self):
        import pandas
        return pandas.DataFrame(self.records)


def tune(protocol, source, target, out_dir="", reoptimise=False, threads=2):
    """Controller tuning of `ehtm tune`: the rows of the Kistemaker protocol
    (a path or a dict; its `tuning` block says which rows, the bounds and the
    budget) tuned on `source` and carried to `target` unchanged. Returns a
    Tuning."""
    return Tuning(*_ehtm.tune(_path_or_dict(protocol, "tune: protocol"),
                              _model_of(source, Arm, "tune: source"),
                              _model_of(target, Arm, "tune: target"), _out_dir(out_dir),
                              bool(reoptimise), _threads(threads)))


def mse(t, angle_deg, t_ref, reference_deg, from_s, to_s, dt_s=0.001):
    """Mean squared error [deg^2] of two sampled signals on a grid from_s..to_s."""
    return _ehtm.mse(_numbers(t, "mse: t"), _numbers(angle_deg, "mse: angle_deg"),
                     _numbers(t_ref, "mse: t_ref"), _numbers(reference_deg, "mse: reference_deg"),
                     _number(from_s, "mse: from_s"), _number(to_s, "mse: to_s"),
                     _number(dt_s, "mse: dt_s"))


def peak_velocity(t, omega_deg_s, from_s, to_s):
    """The largest abs(omega) [deg/s] in [from_s, to_s]."""
    return _ehtm.peak_velocity(_numbers(t, "peak_velocity: t"),
                               _numbers(omega_deg_s, "peak_velocity: omega_deg_s"),
                               _number(from_s, "peak_velocity: from_s"),
                               _number(to_s, "peak_velocity: to_s"))


def settling_time(t, angle_deg, target_deg, band_deg, from_s, to_s):
    """Time [s] from from_s after which abs(angle - target) <= band to to_s; < 0: never."""
    return _ehtm.settling_time(_numbers(t, "settling_time: t"),
                               _numbers(angle_deg, "settling_time: angle_deg"),
                               _number(target_deg, "settling_time: target_deg"),
                               _number(band_deg, "settling_time: band_deg"),
                               _number(from_s, "settling_time: from_s"),
                               _number(to_s, "settling_time: to_s"))
