"""ehtm.study: parameter studies on this machine's threads or a Dask cluster
(`ehtm-study run STUDY.json --out DIR`, or `python3 -m ehtm.study run ...`).

A study file declares a base (a Kistemaker row on an arm, or an analytic test
function), the parameters to vary (each a path into the inputs, a range and a
unit), the outputs, and the method: `grid`, `sample` (Sobol low-discrepancy or
random, seeded) or `sensitivity` (Saltelli's scheme with OpenTURNS: first-order
and total Sobol indices with bootstrap confidence intervals).

Samples go in chunks to the threads of this process (one per core by default:
the C++ runs release the GIL), or with `--scheduler` to the workers of a running
`dask scheduler`, here or on a cluster. Rows are appended to
`results.csv.part` as chunks arrive (flushed and synced per chunk); `--resume`
skips the sample ids already there. When every sample is in, `results.csv` is
written sorted by sample id, so the same study and seed give the same file
whatever the number of workers. A sample that fails is recorded with its error
and never stops the study.

The file format is declared once, in FIELDS below; `ehtm-study format` prints it
(docs/studies.md's "Study file" section is that output).
"""

import argparse
import concurrent.futures
import copy
import csv
import functools
import io
import json
import math
import os
import signal
import sys
import time

import numpy as np

import ehtm
from ehtm import InputError
from ehtm.study_report import keeps_ctrl_c, prepare_plotting, write_atomic, write_report

METHODS = ("grid", "sample", "sensitivity")
SAMPLERS = ("sobol", "random")
BASES = ("kistemaker", "simulate", "ishigami")
ESTIMATORS = ("saltelli", "martinez", "jansen", "mauntz_kucherenko")
MODES = ("value", "scale")
DISTRIBUTIONS = ("uniform", "loguniform")


def _bound_text(x):
    """A range bound as the docs write it: 10^5, 2^32 - 1, 1000, 0.5."""
    if x >= 1e5 and math.log10(x) == int(math.log10(x)):
        return f"10^{int(math.log10(x))}"
    if x == 2 ** 32 - 1:
        return "2^32 - 1"
    return str(int(x)) if x == int(x) else str(x)


class Num:
    """A number field's check: its default (None: required), its range, and
    whether it is whole; the docs' default and allowed columns come from it."""

    def __init__(self, default, lo, hi, integer=False, open_lo=False, open_hi=False,
                 default_text=None):
        self.default, self.lo, self.hi, self.integer = default, lo, hi, integer
        self.open_lo, self.open_hi = open_lo, open_hi
        self._default_text = default_text

    def default_text(self):
        if self._default_text is not None:
            return self._default_text
        return "required" if self.default is None else json.dumps(self.default)

    def allowed_text(self):
        return (f"{'(' if self.open_lo else '['}{_bound_text(self.lo)}, "
                f"{_bound_text(self.hi)}{')' if self.open_hi else ']'}")

    def read(self, obj, key, ctx):
        return _number(obj, key, ctx, self.default, self.lo, self.hi, self.integer,
                       self.open_lo, self.open_hi)


class Choice:
    """A string field's check: its default (None: required) and its choices."""

    def __init__(self, default, choices):
        self.default, self.choices = default, choices

    def default_text(self):
        return "required" if self.default is None else json.dumps(self.default)

    def allowed_text(self):
        return ", ".join(self.choices)

    def read(self, obj, key, ctx):
        return _string(obj, key, ctx, self.default, self.choices)


class Str:
    """A string field's check: its default (None: required) and what the docs
    say it may hold."""

    def __init__(self, default, allowed="free text"):
        self.default, self.allowed = default, allowed

    def default_text(self):
        return "required" if self.default is None else json.dumps(self.default)

    def allowed_text(self):
        return self.allowed

    def read(self, obj, key, ctx):
        return _string(obj, key, ctx, self.default)


# The format, declared once: (name, type, unit, default, allowed, description),
# or (name, type, unit, check, description) for a field whose default and
# allowed values come from its check (Num, Choice), read by _read_field.
# "required" as the default makes a field required.
FIELDS = {
    "Study file": (
        "A parameter study of `ehtm-study run` (experiments/sensitivity/study.json). "
        "Paths in it are relative to the file's folder.",
        [
            ("description", "string", "-", Str(""), "what the study asks"),
            ("base", "object", "-", "required", "see Study file: base", "what one sample runs"),
            ("parameters", "array of objects", "-", "required", "see Study file: parameter; "
             "names unique", "the inputs to vary"),
            ("outputs", "array of strings", "-", "required",
             "the base's outputs (see Study file: base)", "what each sample reports"),
            ("method", "string", "-", Choice(None, METHODS),
             "grid: every combination of the parameters' levels; sample: `size` points; "
             "sensitivity: Saltelli's design of `size` base points (size (d + 2) runs) and "
             "first-order and total Sobol indices"),
            ("sampler", "string", "-", Choice("sobol", SAMPLERS),
             "method sample: scrambled Sobol low-discrepancy points (scipy.stats.qmc) or "
             "uniform random ones"),
            ("size", "integer", "-",
             Num(None, 1, 1e7, integer=True, default_text="required for sample and sensitivity"),
             "points (sample) or Saltelli base points (sensitivity)"),
            ("quick_size", "integer", "-", "size / 8, at least 4", "[1, size]",
             "the size of `--quick`"),
            ("seed", "integer", "-", Num(1, 0, 2 ** 32 - 1, integer=True),
             "of the sampler and the bootstrap"),
            ("bootstrap", "integer", "-", Num(200, 10, 1e5, integer=True),
             "bootstrap resamples of the confidence intervals"),
            ("confidence", "number", "-", Num(0.95, 0, 1, open_lo=True, open_hi=True),
             "level of the intervals"),
            ("estimator", "string", "-", Choice("mauntz_kucherenko", ESTIMATORS),
             "the OpenTURNS estimator of the indices from Saltelli's design (on the bundled "
             "study, Mauntz-Kucherenko's intervals are 3 to 4 times narrower than Saltelli's)"),
            ("chunk_size", "integer", "-", Num(32, 1, 1e6, integer=True),
             "samples per Dask task (task overhead is a few ms; a chunk should take at "
             "least 0.1 s)"),
            ("reference_ranking", "array of objects", "-", "[]",
             'objects {"group": name, "effect_pct": number}, most influential first',
             "a published ranking of parameter groups to compare ours with in report.md"),
            ("ranking_outputs", "array of strings", "-", "all outputs", "outputs of the study",
             "the outputs whose total indices rank the groups in report.md"),
            ("sources", "string", "-", Str(""), "where the ranges come from"),
        ],
    ),
    "Study file: base": (
        "What one sample runs.",
        [
            ("kind", "string", "-", Choice(None, BASES),
             "kistemaker: one row of a Kistemaker protocol on one arm, scored against the "
             "reconstructed reference (outputs mse_deg2, peak_velocity_step<k>_deg_s, "
             "settling_time_step<k>_s (NaN: never), final_angle_deg, peak_muscle_force_N); "
             "simulate: an arm under a protocol of `ehtm simulate` (outputs final_angle_deg, "
             "min_angle_deg, max_angle_deg, peak_velocity_deg_s, peak_muscle_force_N); "
             "ishigami: the analytic test function y = sin x1 + 7 sin^2 x2 + 0.1 x3^4 sin x1 "
             "(output y), whose Sobol indices are known"),
            ("arm", "string", "-", "required (kistemaker, simulate)", "an arm model file",
             "the arm"),
            ("protocol", "string", "-", "required (kistemaker, simulate)",
             "a Kistemaker protocol file; a protocol of `ehtm simulate`",
             "the movement, its integrator (and its rows)"),
            ("controller", "string", "-", "required (kistemaker)", "a row of the protocol",
             "the row each sample runs"),
            ("equilibria", "string", "-", "optimised once, cached in the output folder",
             "an equilibrium file of the arm", "the equilibria the row switches between; "
             "a sample varies the muscles and the controller, never this command"),
        ],
    ),
    "Study file: parameter": (
        "One varied input: its path, range and unit.",
        [
            ("name", "string", "-", Str(None, "unique in the study"), "its column in results.csv"),
            ("path", "string", "-", "required",
             "muscles.<*|group|id>.<muscle field> or muscles.<...>.activation.<field>; "
             "row.<field> (kp, kd_s, lambda_shift_duration_s, kp_by_group.<group>, ...); "
             "protocol.<field>[.<field or index>...] (delay_s; simulate: e.g. "
             "loads.0.schedule, controllers.BEF.kp); stimulation_scale, elbow_load_N_m "
             "(kistemaker); x1, x2, x3 (ishigami)", "where the value goes"),
            ("range", "array of numbers", "see unit", "required", "[lower, upper], lower < upper",
             "the interval (of the value, or of the factor with mode scale)"),
            ("mode", "string", "-", Choice("value", MODES),
             "value: the input is set to the number; scale: the base value is multiplied "
             "by it (per muscle)"),
            ("distribution", "string", "-", Choice("uniform", DISTRIBUTIONS),
             "how the range is sampled"),
            ("unit", "string", "-", Str(None), "the unit of the range"),
            ("levels", "integer", "-", Num(3, 2, 1000, integer=True),
             "method grid: evenly spaced values"),
            ("group", "string", "-", "the name", "free text",
             "the parameter's group in the report's ranking"),
        ],
    ),
}

SIMULATE_OUTPUTS = ("final_angle_deg", "peak_velocity_deg_s", "peak_muscle_force_N",
                    "min_angle_deg", "max_angle_deg")
ISHIGAMI_OUTPUTS = ("y",)


def format_markdown():
    """The study file's format as Markdown tables (from FIELDS)."""
    out = []
    for title, (intro, fields) in FIELDS.items():
        out.append(f"## {title}\n\n{intro}\n\n| field | type | unit | default | allowed | "
                   "description |\n|---|---|---|---|---|---|")
        for field in fields:
            if len(field) == 5:
                name, kind, unit, check, doc = field
                default, allowed = check.default_text(), check.allowed_text()
            else:
                name, kind, unit, default, allowed, doc = field
            out.append(f"| `{name}` | {kind} | {unit} | {default} | {allowed} | {doc} |")
        out.append("")
    return "\n".join(out)


# Reading and checking -----------------------------------------------------------

def _known(section):
    return [f[0] for f in FIELDS[section][1]]


def _read_field(obj, section, key, ctx):
    """The field checked and read as FIELDS declares it (its Num or Choice)."""
    check = next(f[3] for f in FIELDS[section][1] if f[0] == key)
    return check.read(obj, key, ctx)


def _check_fields(obj, section, ctx):
    if not isinstance(obj, dict):
        raise InputError(f"{ctx}: must be an object, got {json.dumps(obj)}")
    for key in obj:
        if key not in _known(section):
            raise InputError(f"{ctx}: unknown field '{key}' (known: {', '.join(_known(section))})")


def _number(obj, key, ctx, default=None, lo=-math.inf, hi=math.inf, integer=False,
            open_lo=False, open_hi=False):
    if key not in obj:
        if default is None:
            raise InputError(f"{ctx}: required field '{key}' is missing")
        return default
    v = obj[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or \
            (integer and v != int(v)):
        raise InputError(f"{ctx}: field '{key}' must be {'a whole' if integer else 'a finite'} "
                         f"number, got {json.dumps(v)}")
    if v < lo or v > hi or (open_lo and v == lo) or (open_hi and v == hi):
        raise InputError(f"{ctx}: field '{key}' = {v} is outside the allowed range "
                         f"{'(' if open_lo else '['}{lo}, {hi}{')' if open_hi else ']'}")
    return int(v) if integer else float(v)


def _string(obj, key, ctx, default=None, choices=None):
    if key not in obj:
        if default is None:
            raise InputError(f"{ctx}: required field '{key}' is missing")
        return default
    v = obj[key]
    if not isinstance(v, str):
        raise InputError(f"{ctx}: field '{key}' must be a string, got {json.dumps(v)}")
    if choices is not None and v not in choices:
        raise InputError(f"{ctx}: field '{key}' = \"{v}\" is not one of {', '.join(choices)}")
    return v


def _file(base_dir, obj, key, ctx, required=True):
    if key not in obj and not required:
        return None
    path = os.path.join(base_dir, _string(obj, key, ctx))
    if not os.path.isfile(path):
        raise InputError(f"{ctx}: field '{key}' = \"{obj[key]}\": no such file ({path})")
    return path


MAX_INPUT_BYTES = 256 << 20  # as the C++ readers' (common/input_file.h)
MAX_SAMPLES = 10 ** 7  # the largest study: size, or a grid's product of levels


def _no_duplicates(pairs, ctx):
    keys = set()
    for k, _ in pairs:
        if k in keys:
            raise InputError(f"{ctx}: field '{k}' is given twice in one object")
        keys.add(k)
    return dict(pairs)


def _read_json_file(path, what):
    """A JSON file through the same gate as the C++ readers: a regular file of
    bounded size, bounded nesting, no key twice; InputError naming it."""
    if os.path.isdir(path):
        raise InputError(f"{path}: is a folder, not a {what}")
    if not os.path.isfile(path):
        raise InputError(f"{path}: cannot read the {what} (no such regular file)")
    if os.path.getsize(path) > MAX_INPUT_BYTES:
        raise InputError(f"{path}: more than an input file may have ({MAX_INPUT_BYTES >> 20} MiB)")
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f, object_pairs_hook=lambda pairs: _no_duplicates(pairs, path))
    except OSError as e:
        raise InputError(f"{path}: cannot read the {what} ({e.strerror})") from None
    except UnicodeDecodeError:
        raise InputError(f"{path}: the {what} is not UTF-8 text") from None
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: not valid JSON ({e.msg}, line {e.lineno})") from None
    except RecursionError:
        raise InputError(f"{path}: nested too deeply to be a {what}") from None


def read_study(path):
    """The study file, checked: a dict with every default filled in and paths
    resolved. InputError naming the file and the field."""
    if not isinstance(path, (str, os.PathLike)):
        raise InputError(f"study: expected a file path, got a {type(path).__name__}")
    raw = _read_json_file(os.fspath(path), "study file")
    return check_study(raw, os.fspath(path), os.path.dirname(os.path.abspath(path)))


def check_study(raw, ctx, base_dir):
    _check_fields(raw, "Study file", ctx)
    s = {"description": _read_field(raw, "Study file", "description", ctx)}
    b = raw.get("base")
    if b is None:
        raise InputError(f"{ctx}: required field 'base' is missing")
    bctx = ctx + ": base"
    _check_fields(b, "Study file: base", bctx)
    kind = _read_field(b, "Study file: base", "kind", bctx)
    base = {"kind": kind}
    if kind == "kistemaker":
        base["arm"] = _file(base_dir, b, "arm", bctx)
        base["protocol"] = _file(base_dir, b, "protocol", bctx)
        base["controller"] = _string(b, "controller", bctx)
        base["equilibria"] = _file(base_dir, b, "equilibria", bctx, required=False)
        rows = ehtm._ehtm.kistemaker_row_labels(base["protocol"])
        if base["controller"] not in rows:
            raise InputError(f"{bctx}: field 'controller' = \"{base['controller']}\" is not a "
                             f"row of {base['protocol']} ({', '.join(rows)})")
        outputs_allowed = list(ehtm._ehtm.kistemaker_sample_outputs(base["protocol"]))
    elif kind == "simulate":
        base["arm"] = _file(base_dir, b, "arm", bctx)
        base["protocol"] = _file(base_dir, b, "protocol", bctx)
        for key in ("controller", "equilibria"):
            if key in b:
                raise InputError(f"{bctx}: field '{key}' is for a kistemaker base")
        outputs_allowed = list(SIMULATE_OUTPUTS)
    else:
        for key in ("arm", "protocol", "controller", "equilibria"):
            if key in b:
                raise InputError(f"{bctx}: field '{key}' is for a kistemaker base")
        outputs_allowed = list(ISHIGAMI_OUTPUTS)
    s["base"] = base

    params = raw.get("parameters")
    if not isinstance(params, list) or not params:
        raise InputError(f"{ctx}: field 'parameters' must be a non-empty array of objects")
    s["parameters"] = []
    for i, p in enumerate(params):
        pctx = f"{ctx}: parameters[{i}]"
        _check_fields(p, "Study file: parameter", pctx)
        q = {"name": _read_field(p, "Study file: parameter", "name", pctx),
             "path": _string(p, "path", pctx),
             "mode": _read_field(p, "Study file: parameter", "mode", pctx),
             "distribution": _read_field(p, "Study file: parameter", "distribution", pctx),
             "unit": _read_field(p, "Study file: parameter", "unit", pctx),
             "levels": _read_field(p, "Study file: parameter", "levels", pctx)}
        q["group"] = _string(p, "group", pctx, q["name"])
        r = p.get("range")
        if not (isinstance(r, list) and len(r) == 2 and all(
                isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
                for x in r) and r[0] < r[1]):
            raise InputError(f"{pctx}: field 'range' must be [lower, upper] with lower < upper, "
                             f"got {json.dumps(r)}")
        if q["distribution"] == "loguniform" and r[0] <= 0:
            raise InputError(f"{pctx}: field 'range' = {json.dumps(r)}: a loguniform range "
                             "must be positive")
        if not math.isfinite(r[1] - r[0]):
            raise InputError(f"{pctx}: field 'range' = {json.dumps(r)}: its width is not a "
                             "finite number")
        q["range"] = [float(r[0]), float(r[1])]
        _check_path(q, kind, pctx)
        if any(q["name"] == other["name"] for other in s["parameters"]):
            raise InputError(f"{pctx}: field 'name' = \"{q['name']}\" is used twice")
        s["parameters"].append(q)

    outs = raw.get("outputs")
    if not isinstance(outs, list) or not outs or not all(isinstance(o, str) for o in outs):
        raise InputError(f"{ctx}: field 'outputs' must be a non-empty array of output names")
    for o in outs:
        if o not in outputs_allowed:
            raise InputError(f"{ctx}: field 'outputs' names \"{o}\", not an output of a {kind} "
                             f"base ({', '.join(outputs_allowed)})")
    s["outputs"] = list(outs)
    s["method"] = _read_field(raw, "Study file", "method", ctx)
    s["sampler"] = _read_field(raw, "Study file", "sampler", ctx)
    if s["method"] == "grid":
        if "size" in raw:
            raise InputError(f"{ctx}: field 'size' is not used by method grid (levels are)")
        s["size"] = math.prod(q["levels"] for q in s["parameters"])  # exact, no overflow
        if s["size"] > MAX_SAMPLES:
            raise InputError(f"{ctx}: the grid's levels make {s['size']} samples, more than a "
                             f"study may have ({MAX_SAMPLES})")
    else:
        s["size"] = _read_field(raw, "Study file", "size", ctx)
    s["quick_size"] = _number(raw, "quick_size", ctx, max(4, s["size"] // 8) if
                              s["method"] != "grid" else s["size"], 1, s["size"], integer=True)
    for key in ("seed", "bootstrap", "confidence", "estimator", "chunk_size"):
        s[key] = _read_field(raw, "Study file", key, ctx)
    s["sources"] = _read_field(raw, "Study file", "sources", ctx)
    ranking = raw.get("reference_ranking", [])
    if not isinstance(ranking, list) or not all(
            isinstance(g, dict) and set(g) == {"group", "effect_pct"} and
            isinstance(g["group"], str) and isinstance(g["effect_pct"], (int, float))
            for g in ranking):
        raise InputError(f"{ctx}: field 'reference_ranking' must be an array of "
                         '{"group": name, "effect_pct": number}')
    s["reference_ranking"] = ranking
    ro = raw.get("ranking_outputs", s["outputs"])
    if not isinstance(ro, list) or not all(o in s["outputs"] for o in ro):
        raise InputError(f"{ctx}: field 'ranking_outputs' must list outputs of the study")
    s["ranking_outputs"] = ro
    s["file"] = ctx
    return s


# The muscle's and the activation models' numeric fields, from the C++ tables.
MUSCLE_FIELDS = tuple(f for f in ehtm._ehtm.field_names("muscle") if f != "activation")
ACTIVATION_FIELDS = tuple(sorted({f for model in ("zajac", "hatze", "hatze_simplified", "constant")
                                  for f in ehtm._ehtm.field_names("activation:" + model)
                                  if f != "model"}))


def _check_path(q, kind, ctx):
    parts = q["path"].split(".")
    bad = InputError(f"{ctx}: field 'path' = \"{q['path']}\" is not a path of a {kind} base "
                     "(see Study file: parameter)")
    if kind == "ishigami":
        if q["path"] not in ("x1", "x2", "x3") or q["mode"] != "value":
            raise bad
        return
    if kind == "simulate" and parts[0] in ("row",) or (
            kind == "simulate" and q["path"] in ("stimulation_scale", "elbow_load_N_m")):
        raise bad
    if parts[0] == "muscles":
        ok = (len(parts) == 3 and parts[2] in MUSCLE_FIELDS) or (
            len(parts) == 4 and parts[2] == "activation" and parts[3] in ACTIVATION_FIELDS)
        if not ok:
            raise bad
    elif parts[0] in ("row", "protocol"):
        if len(parts) < 2:
            raise bad
    elif q["path"] in ("stimulation_scale", "elbow_load_N_m"):
        pass
    else:
        raise bad
    if q["mode"] == "scale" and parts[0] != "muscles":
        raise InputError(f"{ctx}: field 'mode' = \"scale\" is for muscles.* paths")


def _read_json(path):
    return _read_json_file(path, "file")


# Samples ------------------------------------------------------------------------

def _to_range(u, q):
    lo, hi = q["range"]
    if q["distribution"] == "loguniform":
        return math.exp(math.log(lo) + u * (math.log(hi) - math.log(lo)))
    return lo + u * (hi - lo)


def _distribution(ot, study):
    marginals = []
    for q in study["parameters"]:
        lo, hi = q["range"]
        marginals.append(ot.LogUniform(math.log(lo), math.log(hi))
                         if q["distribution"] == "loguniform" else ot.Uniform(lo, hi))
    return ot.ComposedDistribution(marginals)


def make_samples(study, size):
    """The input points (rows: samples, columns: parameters), from the seed."""
    params = study["parameters"]
    d = len(params)
    if study["method"] == "grid":
        axes = [np.linspace(0, 1, q["levels"]) for q in params]
        mesh = np.array(np.meshgrid(*axes, indexing="ij")).reshape(d, -1).T
        return np.array([[_to_range(u, q) for u, q in zip(row, params)] for row in mesh])
    if study["method"] == "sample":
        if study["sampler"] == "sobol":
            from scipy.stats import qmc
            u = qmc.Sobol(d, scramble=True, seed=study["seed"]).random(size)
        else:
            u = np.random.default_rng(study["seed"]).random((size, d))
        return np.array([[_to_range(x, q) for x, q in zip(row, params)] for row in u])
    return _saltelli_design(study, size)


@keeps_ctrl_c
def _saltelli_design(study, size):
    import openturns as ot
    ot.RandomGenerator.SetSeed(study["seed"])
    design = ot.SobolIndicesExperiment(_distribution(ot, study), size, False).generate()
    return np.array(design)


# One sample on a worker ------------------------------------------------------------

def _select(model, selector):
    muscles = model["muscles"]
    if selector == "*":
        return muscles
    chosen = [m for m in muscles if m["id"] == selector or m.get("group") == selector]
    if not chosen:
        raise InputError(f"no muscle or group '{selector}' in {model.get('name')}")
    return chosen


def _muscle_defaults(model):
    """Each muscle's full fields, by id: the defaults of those not written in
    the model (Table 1), from the C++ table. Read once, into the base."""
    return {m["id"]: ehtm.Muscle(m["params"]).to_dict() for m in model["muscles"]}


def _with_own_muscle_params(model):
    """The model with each muscle's params (and their activation) copied: all
    that a sample changes, at a tenth of a deep copy's cost."""
    muscles = []
    for m in model["muscles"]:
        p = dict(m["params"])
        if isinstance(p.get("activation"), dict):
            p["activation"] = dict(p["activation"])
        muscles.append(dict(m, params=p))
    return dict(model, muscles=muscles)


def _apply(values, params, base):
    """The inputs of one sample: (model dict, protocol dict, variation)."""
    model = _with_own_muscle_params(base["model"]) if any(
        q["path"].startswith("muscles.") for q in params) else base["model"]
    protocol = copy.deepcopy(base["protocol"]) if any(
        q["path"].split(".")[0] in ("protocol", "row") for q in params) else base["protocol"]
    variation = {"stimulation_scale": 1.0, "elbow_load_N_m": 0.0}
    for v, q in zip(values, params):
        parts = q["path"].split(".")
        if parts[0] == "muscles":
            for m in _select(model, parts[1]):
                p = m["params"]
                target, key = (p.setdefault("activation", {}), parts[3]) if len(parts) == 4 \
                    else (p, parts[2])
                if q["mode"] == "scale":
                    # A field set in this sample (or in the model) scales from its
                    # value; one left out from the base muscle's default.
                    if key in target:
                        current = target[key]
                    else:
                        full = base["muscle_defaults"][m["id"]]
                        current = full["activation"][key] if len(parts) == 4 else full[key]
                    target[key] = current * v
                else:
                    target[key] = v
        elif parts[0] == "protocol":
            _set(protocol, parts[1:], v)
        elif parts[0] == "row":
            rows, i = protocol["controllers"], base["row_index"]
            if isinstance(rows[i], str):  # the paper's row of a type, as an object
                rows[i] = {"type": rows[i]}
            _set(rows[i], parts[1:], v)
        else:
            variation[q["path"]] = v
    return model, protocol, variation


def _set(obj, keys, value):
    for k in keys[:-1]:
        obj = obj[int(k)] if isinstance(obj, list) else obj.setdefault(k, {})
    if isinstance(obj, list):
        obj[int(keys[-1])] = value
    else:
        obj[keys[-1]] = value


def _ishigami(x):
    return {"y": math.sin(x[0]) + 7 * math.sin(x[1]) ** 2 + 0.1 * x[2] ** 4 * math.sin(x[0])}


def evaluate(values, params, outputs, base):
    """One sample: its outputs (NaN where a run gives none) and an error text ("" if none)."""
    try:
        if base["kind"] == "ishigami":
            result = _ishigami(values)
        elif base["kind"] == "simulate":
            model, protocol, _ = _apply(values, params, base)
            arm = base["arm"] if model is base["model"] else ehtm.Arm(model)
            try:
                run = arm.simulate(protocol)
            except ehtm.SimulationError as e:
                return [math.nan] * len(outputs), f"simulation failed at t = {e.time_s:.6g} s: " \
                    f"{e.reason}"
            forces = [m.F_MTU for m in run.muscles.values()]
            result = {"final_angle_deg": run.angle_deg[-1], "min_angle_deg": run.angle_deg.min(),
                      "max_angle_deg": run.angle_deg.max(),
                      "peak_velocity_deg_s": np.abs(run.omega_deg_s).max(),
                      "peak_muscle_force_N": max(f.max() for f in forces)}
        else:
            model, protocol, variation = _apply(values, params, base)
            arm = base["arm"] if model is base["model"] else ehtm.Arm(model)
            result = ehtm._ehtm.kistemaker_sample(
                protocol, arm._model, base["equilibria"], base["controller"],
                float(variation["stimulation_scale"]), float(variation["elbow_load_N_m"]),
                "peak_muscle_force_N" in outputs)
            if result["failed"]:
                return [math.nan] * len(outputs), (
                    f"simulation failed at t = {result['time_s']:.6g} s: {result['failure']}")
    except (InputError, ehtm.SimulationError) as e:
        return [math.nan] * len(outputs), f"{type(e).__name__}: {e}"
    missing = [o for o in outputs if o not in result]
    if missing:  # a renamed output is a bug, never a row of errors
        raise RuntimeError(f"the base gives no output {', '.join(missing)} "
                           f"(it gives {', '.join(result)})")
    return [float(result[o]) for o in outputs], ""


def run_chunk(base, params, outputs, chunk):
    """A chunk on a worker: [(sample id, values)] -> rows (id, values, outputs, error)."""
    if base["kind"] in ("kistemaker", "simulate") and "arm" not in base:
        base = dict(base, arm=_worker_arm(json.dumps(base["model"], sort_keys=True)))
    rows = []
    for sample_id, values in chunk:
        outs, error = evaluate(values, params, outputs, base)
        rows.append((sample_id, list(values), outs, error))
    return rows


# The base arm, built once per worker process and reused by every chunk.
@functools.lru_cache(maxsize=4)
def _worker_arm(model_json):
    return ehtm.Arm(json.loads(model_json))


def prepare_base(study, out_dir, log):
    """The base as the workers get it: dicts only (they travel), equilibria
    found once here (cached in out_dir/base_equilibria.json)."""
    b = study["base"]
    if b["kind"] == "ishigami":
        return {"kind": "ishigami"}
    model = _read_json(b["arm"])
    protocol = _read_json(b["protocol"])
    if b["kind"] == "simulate":
        # Checked once on the client: a bad base is an input error before any worker.
        ehtm.Arm(model).simulate(protocol)
        return {"kind": "simulate", "model": model, "protocol": protocol,
                "muscle_defaults": _muscle_defaults(model)}
    if b["equilibria"]:
        eps = _read_json(b["equilibria"])
    else:
        # The C++ cache (<source label>_eps.json in out_dir, keyed on the arm,
        # the search and the angles), as `ehtm kistemaker` keeps it.
        log("the base arm's equilibria (optimised once, cached in the output folder)")
        eps = ehtm._ehtm.kistemaker_equilibria(protocol, ehtm.Arm(model)._model, out_dir, 2)
    # Checked once on the client: a bad base is an input error before any worker.
    ehtm._ehtm.kistemaker_sample(protocol, ehtm.Arm(model)._model, eps, b["controller"], 1.0,
                                 0.0, False)
    labels = ehtm._ehtm.kistemaker_row_labels(protocol)
    protocol.setdefault("controllers", labels)  # the default rows, written out for row.* paths
    return {"kind": "kistemaker", "model": model, "protocol": protocol, "equilibria": eps,
            "muscle_defaults": _muscle_defaults(model),
            "controller": b["controller"], "row_index": labels.index(b["controller"])}


def check_parameters(study, base, threads=1):
    """Each parameter's path checked against the base before any worker
    starts: one sample with it at its range's midpoint (the others at the
    base) must read through the C++ tables, so a path that names no field is
    an InputError naming the parameter, not a study of failed rows. A
    Kistemaker sample is built and started there, not integrated (every
    input is checked before a run integrates). The checks run on `threads`
    threads; the first parameter in the file's order that fails is the one
    named."""
    if base["kind"] == "ishigami":
        return

    def check(i):
        q = study["parameters"][i]
        mid = 0.5 * (q["range"][0] + q["range"][1])
        try:
            model, protocol, variation = _apply([mid], [q], base)
            arm = ehtm.Arm(model)
            if base["kind"] == "simulate":
                arm.simulate(protocol)
            else:
                ehtm._ehtm.kistemaker_check(protocol, arm._model, base["equilibria"],
                                            base["controller"],
                                            float(variation["stimulation_scale"]),
                                            float(variation["elbow_load_N_m"]))
        except InputError as e:
            return f"{study['file']}: parameters[{i}] ('{q['name']}', path {q['path']}): {e}"
        except ehtm.SimulationError:
            pass  # the path reads; a run that fails at the midpoint is a result
        return None

    with concurrent.futures.ThreadPoolExecutor(threads) as pool:
        for error in pool.map(check, range(len(study["parameters"]))):
            if error:
                raise InputError(error)


# Files ---------------------------------------------------------------------------

def _header(study):
    return ["sample_id"] + [q["name"] for q in study["parameters"]] + study["outputs"] + ["error"]


def _format_row(row):
    sample_id, values, outs, error = row
    return [str(sample_id)] + [repr(float(v)) for v in values] + \
        ["" if math.isnan(o) else repr(float(o)) for o in outs] + [error]


def read_partial(path, study):
    """Rows already in a results file (a cut-short last line is dropped)."""
    if not os.path.exists(path) or os.path.getsize(path) == 0:
        return {}  # nothing written yet (a kill before the header reached the disk)
    if not os.path.isfile(path):
        raise InputError(f"{path}: is not a regular file")
    try:
        with open(path, newline="", encoding="utf-8") as f:
            text = f.read()
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"{path}: cannot be read as this study's results ({e})") from None
    if text and not text.endswith("\n"):
        text = text[: text.rfind("\n") + 1]  # a row cut short by a kill
    reader = csv.reader(io.StringIO(text))
    header = next(reader, None)
    if header != _header(study):
        raise InputError(f"{path}: its columns are not this study's ({', '.join(_header(study))})")
    d = len(study["parameters"])
    rows = {}
    for n, r in enumerate(reader, start=2):
        if len(r) != len(header):
            continue
        try:
            outs = [math.nan if x == "" else float(x) for x in r[1 + d:-1]]
            rows[int(r[0])] = (int(r[0]), [float(x) for x in r[1:1 + d]], outs, r[-1])
        except ValueError:
            raise InputError(f"{path}: line {n} is not a row of this study (damaged? start "
                             "again in another folder)") from None
    return rows


# The study -------------------------------------------------------------------------

def _security(tls):
    if not tls or not any(tls):
        return None
    if not all(tls):
        raise InputError("--tls-ca-file, --tls-cert and --tls-key go together")
    for option, path in zip(("--tls-ca-file", "--tls-cert", "--tls-key"), tls):
        if not os.path.isfile(path):
            raise InputError(f"{option}: no such file: {path}")
        if not os.access(path, os.R_OK):
            raise InputError(f"{option}: cannot read {path}")
    from distributed.security import Security
    ca, cert, key = tls
    return Security(tls_ca_file=ca, tls_client_cert=cert, tls_client_key=key,
                    require_encryption=True)


def run_study(path, out_dir, workers=None, scheduler=None, quick=False, resume=False, tls=None,
              progress=True, log=None):
    """Runs the study file `path` into `out_dir` (see the module's doc).
    Returns a dict: rows (sorted by sample id), samples, timings, indices."""
    log = log or (lambda line: print(line, file=sys.stderr, flush=True))
    study = read_study(path)
    security = _security(tls)
    if scheduler and scheduler.startswith("tls://") and not security:
        raise InputError(f"--scheduler {scheduler}: a TLS scheduler needs --tls-ca-file, "
                         "--tls-cert and --tls-key")
    if security and not scheduler:
        raise InputError("--tls-ca-file, --tls-cert, --tls-key: only with --scheduler (a "
                         "study without one runs in this process, with no connection)")
    if workers is not None and (not isinstance(workers, int) or workers < 1):
        raise InputError(f"--workers: {workers} is outside the allowed range [1, inf)")
    if workers is not None and scheduler:
        raise InputError("--workers: not with --scheduler (its workers are its own)")
    if not isinstance(out_dir, (str, os.PathLike)):
        raise InputError(f"--out: expected a folder path, got a {type(out_dir).__name__}")
    if os.path.exists(out_dir) and not os.path.isdir(out_dir):
        raise InputError(f"--out {out_dir}: is a file, not a folder")
    try:
        os.makedirs(out_dir, exist_ok=True)
    except OSError as e:
        raise InputError(f"--out {out_dir}: cannot create the folder ({e.strerror})") from None
    size = study["quick_size"] if quick else study["size"]
    final = os.path.join(out_dir, "results.csv")
    partial = final + ".part"
    if not resume and (os.path.exists(partial) or os.path.exists(final)):
        raise InputError(f"--out {out_dir}: has results of a study already (--resume goes on "
                         "with them; or use another folder)")
    started = time.monotonic()
    # The base's equilibria are found on a thread (their C++ releases the
    # GIL) while this one draws the design, and a scheduler is reached on
    # another; the report's plotting loads there while the samples run (the
    # cores are busy either way, and the search need not wait for it). The
    # pool's threads, and Dask's threads started from them, never take
    # Ctrl-C: this one does (a thread's mask is its creator's), and then
    # asks the C++ to stop.
    base_log = []
    threads = workers or os.cpu_count() or 1  # here, without a scheduler
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        def submit(f, *args):
            signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
            try:
                return pool.submit(f, *args)
            finally:
                signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})

        basing = submit(prepare_base, study, out_dir, base_log.append)
        connecting = submit(_connect, scheduler, security) if scheduler else None
        try:
            samples = make_samples(study, size)
            log(f"{study['method']} study of {len(study['parameters'])} parameters: "
                f"{len(samples)} samples (seed {study['seed']}), outputs "
                f"{', '.join(study['outputs'])}")
            done = read_partial(partial, study) if resume else {}
            if resume and not done and os.path.exists(final):
                done = read_partial(final, study)
            for sample_id, row in done.items():
                if sample_id >= len(samples) or not np.array_equal(row[1], samples[sample_id]):
                    raise InputError(f"{partial}: sample {sample_id} is not this study's "
                                     "(another seed, size or --quick?)")
            pending = [(i, samples[i].tolist()) for i in range(len(samples)) if i not in done]
            timings = {"samples": len(samples), "run": len(pending)}
            base = basing.result()
            for line in base_log:
                log(line)
            check_parameters(study, base, 1 if scheduler else threads)
            if study["method"] == "sensitivity":
                submit(prepare_plotting)  # for the report, while the samples run
            if done:
                log(f"resuming: {len(done)} samples done, {len(pending)} to go")
            if connecting and pending:
                timings.update(_run_on_dask(study, base, pending, partial, done, connecting,
                                            progress, log))
            elif pending:
                timings.update(_run_here(study, base, pending, partial, done, threads,
                                         progress, log))
        except KeyboardInterrupt:
            ehtm._ehtm.request_interrupt()  # the equilibria, if still searching
            raise
        finally:
            if connecting:
                _disconnect(connecting)
    rows = [done[i] for i in sorted(done)]
    lines = io.StringIO()
    w = csv.writer(lines, lineterminator="\n")
    w.writerow(_header(study))
    for r in rows:
        w.writerow(_format_row(r))
    write_atomic(final, lines.getvalue())
    if os.path.exists(partial):
        os.remove(partial)
    timings["wall_s"] = time.monotonic() - started
    failed = sum(1 for r in rows if r[3])
    log(f"{len(rows)} samples in {final} ({failed} failed)")
    result = {"study": study, "rows": rows, "samples": samples, "timings": timings,
              "failed": failed}
    result["indices"] = write_report(study, result, out_dir, quick)
    return result


def _connect(scheduler, security):
    """(client, the scheduler's address, seconds taken)."""
    from distributed import Client
    t0 = time.monotonic()
    try:
        client = Client(scheduler, security=security, timeout=30)
    except (OSError, TimeoutError, ValueError) as e:  # ssl.SSLError is an OSError
        raise InputError(f"--scheduler {scheduler}: cannot connect ({e})") from None
    return client, f"scheduler {scheduler}", time.monotonic() - t0


def _disconnect(connecting):
    """Closes what _connect opened (once it has: a failed connection opened
    nothing, and its error is _run_on_dask's to raise, or the base's went first)."""
    try:
        client, _, _ = connecting.result()
    except Exception:  # noqa: BLE001
        return
    client.close()


def _run_on_dask(study, base, pending, partial, done, connecting, progress, log):
    from distributed import as_completed
    client, where, t_cluster = connecting.result()
    n_workers = sum(w["nthreads"] for w in client.scheduler_info()["workers"].values())
    log(f"running on {where} ({n_workers} worker threads), chunks of {study['chunk_size']}")
    # The task by its importable name: under `python3 -m ehtm.study` this
    # module is __main__, which a worker's __main__ is not.
    from ehtm.study import run_chunk as task
    base_future = client.scatter(base, broadcast=True)

    def submit(chunk):
        return client.submit(task, base_future, study["parameters"], study["outputs"], chunk,
                             pure=False)

    timings = _collect(study, pending, partial, done, submit, as_completed, n_workers,
                       progress)
    return dict(timings, cluster_s=t_cluster,
                on=f"{n_workers} Dask worker threads ({where}, reached in {t_cluster:.1f} s)")


def _run_here(study, base, pending, partial, done, threads, progress, log):
    """The chunks on `threads` threads of this process: each sample's run is
    C++ that releases the GIL, so they run in parallel with no server, no
    worker process and no copy of the base."""
    log(f"running on {threads} threads here, chunks of {study['chunk_size']}")
    with concurrent.futures.ThreadPoolExecutor(threads) as pool:
        try:
            return dict(_collect(study, pending, partial, done,
                                 lambda chunk: pool.submit(run_chunk, base, study["parameters"],
                                                           study["outputs"], chunk),
                                 _Completed, threads, progress),
                        on=f"{threads} threads of this process")
        finally:  # after Ctrl-C: the chunks running end, none queued starts
            pool.shutdown(cancel_futures=True)


class _Completed:
    """concurrent.futures' futures as Dask's `as_completed`: iterated as they
    finish, and more added on the way."""

    def __init__(self, futures):
        self._pending = set(futures)

    def add(self, future):
        self._pending.add(future)

    def __iter__(self):
        return self

    def __next__(self):
        if not self._pending:
            raise StopIteration
        finished, _ = concurrent.futures.wait(
            self._pending, return_when=concurrent.futures.FIRST_COMPLETED)
        future = finished.pop()
        self._pending.remove(future)
        return future


def _collect(study, pending, partial, done, submit, completed, n_workers, progress):
    """Every pending chunk through `submit` (chunk -> future), its rows
    appended to `partial` as it finishes (completed: futures -> an iterator
    over them as they finish that takes more with add())."""
    k = study["chunk_size"]
    chunks = (pending[i:i + k] for i in range(0, len(pending), k))
    # A bounded number of chunks in flight, so that a study of millions of
    # samples never holds them all in the scheduler (or here) at once.
    in_flight = max(4, 4 * n_workers)
    futures = completed([submit(c) for _, c in zip(range(in_flight), chunks)])
    new_file = not os.path.exists(partial) or os.path.getsize(partial) == 0
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(pending) + len(done), initial=len(done), unit="sample",
                   file=sys.stderr, smoothing=0.1)
    t1 = time.monotonic()
    with open(partial, "w" if new_file else "a", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        if new_file:  # on the disk before any chunk, so that a resume finds it
            w.writerow(_header(study))
            f.flush()
            os.fsync(f.fileno())
        for future in futures:
            chunk_rows = future.result()
            following = next(chunks, None)
            if following is not None:
                futures.add(submit(following))
            for r in chunk_rows:
                w.writerow(_format_row(r))
                done[r[0]] = r
            f.flush()
            os.fsync(f.fileno())
            if bar:
                bar.update(len(chunk_rows))
    if bar:
        bar.close()
    t_run = time.monotonic() - t1
    return {"run_s": t_run, "workers": n_workers,
            "rate_per_s": len(pending) / t_run if t_run > 0 else math.nan}


# Command line ---------------------------------------------------------------------

def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="ehtm-study", description="Parameter studies of ehtm-arm, here or on Dask. Exit "
        "codes: 0 done, 2 bad input, 3 the study's base failed, 130 interrupted (--resume goes "
        "on), 1 an internal error.")
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a study file")
    run.add_argument("study", help="the study file (JSON)")
    run.add_argument("--out", required=True, help="output folder")
    run.add_argument("--workers", type=int,
                     help="threads here, without --scheduler (default: one per core)")
    run.add_argument("--scheduler", help="address of a running dask scheduler, "
                     "e.g. tcp://HOST:8786 or tls://HOST:8786")
    run.add_argument("--quick", action="store_true", help="the study's quick_size")
    run.add_argument("--resume", action="store_true", help="go on with the results in --out")
    run.add_argument("--tls-ca-file", help="TLS: the certificate authority's certificate")
    run.add_argument("--tls-cert", help="TLS: this client's certificate")
    run.add_argument("--tls-key", help="TLS: this client's private key")
    run.add_argument("--no-progress", action="store_true", help="no progress bar")
    sub.add_parser("format", help="print the study file format (Markdown)")
    args = parser.parse_args(argv)
    if args.command == "format":
        print(format_markdown(), end="")
        return 0
    try:
        r = run_study(args.study, args.out, workers=args.workers, scheduler=args.scheduler,
                      quick=args.quick, resume=args.resume,
                      tls=(args.tls_ca_file, args.tls_cert, args.tls_key),
                      progress=not args.no_progress)
    except InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except ehtm.SimulationError as e:
        print(f"error: {e}", file=sys.stderr)
        return 3
    except KeyboardInterrupt:
        print(f"interrupted: the rows so far are in {args.out}/results.csv.part (--resume goes "
              "on)", file=sys.stderr)
        return 130
    print(f"ehtm-study: {r['timings']['samples']} samples, {r['failed']} failed, "
          f"{r['timings']['wall_s']:.1f} s; results in {args.out}")
    return 0


def exit_now(code):
    """Ends the command with `code` once its output is flushed, without
    tearing down the imported libraries one by one (a tenth of a second of
    OpenTURNS' and matplotlib's finalisers). Every file the study writes is
    closed and synced by then, its threads joined and any client closed."""
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


if __name__ == "__main__":
    exit_now(main())
