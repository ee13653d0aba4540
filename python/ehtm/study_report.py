"""The analysis and report of a parameter study (ehtm.study): Sobol indices by
OpenTURNS from Saltelli's design (the study's estimator, bootstrap
intervals), indices.csv, indices.md, indices.png and report.md."""

import concurrent.futures
import functools
import math
import os
import signal
import threading

import numpy as np


def keeps_ctrl_c(f):
    """f, which uses OpenTURNS, with Python's Ctrl-C kept. Each call into
    OpenTURNS (a destructor's too) installs a SIGINT handler of its own,
    which throws a C++ exception wherever the signal lands: an abort, exit
    134, even in a study waiting on its workers. So Ctrl-C waits while f
    runs, and Python's handler is put back once f has returned (its
    OpenTURNS objects gone): the KeyboardInterrupt comes then."""
    @functools.wraps(f)
    def call(*args, **kwargs):
        main = threading.current_thread() is threading.main_thread()
        handler = signal.getsignal(signal.SIGINT) if main else None
        if main:
            signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
        try:
            return f(*args, **kwargs)
        finally:
            if main:
                if handler is not None:
                    signal.signal(signal.SIGINT, handler)
                signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
    return call


ESTIMATOR_NAMES = {"saltelli": "Saltelli", "martinez": "Martinez", "jansen": "Jansen",
                   "mauntz_kucherenko": "Mauntz-Kucherenko"}


def write_atomic(path, text):
    """Writes `path` under `<path>.part`, synced, then renames it: an
    interrupted write never leaves a cut-short file under the final name."""
    with open(path + ".part", "w") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(path + ".part", path)


@keeps_ctrl_c
def sobol_indices(study, samples, outputs_matrix, size):
    """First-order and total indices with their intervals, per output:
    {output: {"first": [...], "first_lo": [...], ...}} or {output: {"error": text}}."""
    import openturns as ot
    d = len(study["parameters"])
    out = {}
    for j, name in enumerate(study["outputs"]):
        y = outputs_matrix[:, j]
        if not np.all(np.isfinite(y)):
            bad = int(np.sum(~np.isfinite(y)))
            out[name] = {"error": f"{bad} of {len(y)} samples have no value (failed runs or "
                                  "never settled); Saltelli's estimator needs every one"}
            continue
        if np.ptp(y) == 0:
            out[name] = {"error": "the output is constant over the samples"}
            continue
        ot.RandomGenerator.SetSeed(study["seed"])  # the bootstrap's resamples
        estimator = {"saltelli": ot.SaltelliSensitivityAlgorithm,
                     "martinez": ot.MartinezSensitivityAlgorithm,
                     "jansen": ot.JansenSensitivityAlgorithm,
                     "mauntz_kucherenko": ot.MauntzKucherenkoSensitivityAlgorithm}
        algorithm = estimator[study["estimator"]](
            ot.Sample(samples), ot.Sample(y.reshape(-1, 1)), size)
        algorithm.setBootstrapSize(study["bootstrap"])
        algorithm.setConfidenceLevel(study["confidence"])
        first = algorithm.getFirstOrderIndices()
        total = algorithm.getTotalOrderIndices()
        fi = algorithm.getFirstOrderIndicesInterval()
        ti = algorithm.getTotalOrderIndicesInterval()
        out[name] = {
            "first": [first[i] for i in range(d)],
            "first_lo": [fi.getLowerBound()[i] for i in range(d)],
            "first_hi": [fi.getUpperBound()[i] for i in range(d)],
            "total": [total[i] for i in range(d)],
            "total_lo": [ti.getLowerBound()[i] for i in range(d)],
            "total_hi": [ti.getUpperBound()[i] for i in range(d)],
        }
    return out


def group_ranking(study, indices):
    """Groups by the mean over ranking_outputs of the sum of their members'
    total indices (an upper bound of the group's own total index)."""
    groups = []
    for q in study["parameters"]:
        if q["group"] not in groups:
            groups.append(q["group"])
    scores = {}
    for g in groups:
        members = [i for i, q in enumerate(study["parameters"]) if q["group"] == g]
        values = [sum(indices[o]["total"][i] for i in members)
                  for o in study["ranking_outputs"] if "total" in indices[o]]
        scores[g] = float(np.mean(values)) if values else math.nan
    return sorted(scores.items(), key=lambda kv: (-kv[1] if math.isfinite(kv[1]) else 0, kv[0]))


def _f(x, fmt="%.3f"):
    return "" if x is None or not math.isfinite(x) else fmt % x


def write_report(study, result, out_dir, quick):
    rows = result["rows"]
    samples = np.array([r[1] for r in rows])
    outputs = np.array([r[2] for r in rows], dtype=float)
    timings = result["timings"]
    names = [q["name"] for q in study["parameters"]]
    indices = None
    md = [f"# Parameter study: {study['file']}\n", study["description"] + "\n" if
          study["description"] else "",
          f"Method {study['method']}, {timings['samples']} samples"
          f"{' (--quick)' if quick else ''}, seed {study['seed']}; {result['failed']} failed. "
          f"This run simulated {timings['run']} of them in {_f(timings['wall_s'], '%.1f')} s wall"
          + (f" on {timings['on']}, {_f(timings['rate_per_s'], '%.1f')} samples/s"
             if "on" in timings else "") + ".\n",
          "| parameter | path | mode | range | unit | group |\n|---|---|---|---|---|---|"]
    for q in study["parameters"]:
        md.append(f"| {q['name']} | `{q['path']}` | {q['mode']} | [{q['range'][0]:g}, "
                  f"{q['range'][1]:g}] | {q['unit']} | {q['group']} |")
    if study["sources"]:
        md.append("\nRanges: " + study["sources"])
    md.append("\n| output | min | mean | max |\n|---|---|---|---|")
    for j, o in enumerate(study["outputs"]):
        y = outputs[:, j][np.isfinite(outputs[:, j])] if len(outputs) else np.array([])
        md.append(f"| {o} | {_f(y.min() if y.size else None)} | "
                  f"{_f(y.mean() if y.size else None)} | {_f(y.max() if y.size else None)} |")
    failures = [r for r in rows if r[3]]
    if failures:
        md.append(f"\nFailed samples ({len(failures)}; their error is in results.csv), first: "
                  f"{failures[0][0]}: {failures[0][3]}")
    if study["method"] == "sensitivity":
        size = study["quick_size"] if quick else study["size"]
        indices = sobol_indices(study, samples, outputs, size)
    # The page's C++ writes it (4 MB with plotly.js) on a thread while this
    # one draws the indices' figure.
    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        page = pool.submit(write_page, study, samples, outputs, indices,
                           os.path.join(out_dir, "report.html"), quick)
        if indices is not None:
            _write_indices(study, indices, out_dir, names)
            md.append(f"\n## Sobol indices\n\n{ESTIMATOR_NAMES[study['estimator']]}'s estimator "
                      "on Saltelli's design (OpenTURNS), "
                      f"{study['bootstrap']} bootstrap resamples, {study['confidence']:g} "
                      "intervals: indices.md, indices.csv, indices.png.\n")
            ranking = group_ranking(study, indices)
            md.append(f"**Ranking** of the groups by their total index (summed over members, "
                      f"mean over {', '.join(study['ranking_outputs'])}):\n")
            for k, (g, s) in enumerate(ranking):
                md.append(f"{k + 1}. {g}: {_f(s)}")
            if study["reference_ranking"]:
                md.append("\n" + _compare(ranking, study["reference_ranking"]))
        write_atomic(os.path.join(out_dir, "report.md"), "\n".join(md) + "\n")
        page.result()
    return indices


SCATTER_POINTS = 1000  # samples drawn per scatter (every sample is in results.csv)


def _finite(x):
    return float(x) if x is not None and math.isfinite(x) else None


def write_page(study, samples, outputs, indices, path, quick):
    """report.html: the study's tables, the Sobol indices with their
    intervals, and each output against each parameter (one self-contained
    page, as `ehtm report` writes)."""
    from . import _ehtm
    names = [q["name"] for q in study["parameters"]]
    tables = [{"title": "Parameters", "columns": ["parameter", "path", "mode", "low", "high",
                                                  "unit", "group"],
               "rows": [[q["name"], q["path"], q["mode"], q["range"][0], q["range"][1],
                         q["unit"], q["group"]] for q in study["parameters"]]}]
    summary = []
    for j, o in enumerate(study["outputs"]):
        y = outputs[:, j][np.isfinite(outputs[:, j])] if len(outputs) else np.array([])
        summary.append([o, int(y.size)] + ([float(y.min()), float(y.mean()), float(y.max())]
                                           if y.size else [None, None, None]))
    tables.append({"title": "Outputs", "columns": ["output", "samples", "min", "mean", "max"],
                   "rows": summary})
    figures = []
    if indices:
        rows = []
        for o, ind in indices.items():
            if "error" in ind:
                continue
            for i, n in enumerate(names):
                rows.append([o, n] + [_finite(ind[k][i]) for k in (
                    "first", "first_lo", "first_hi", "total", "total_lo", "total_hi")])
            data = []
            for key, label in (("first", "first order"), ("total", "total")):
                v = np.array(ind[key])
                data.append({"type": "bar", "name": label, "x": names, "y": v.tolist(),
                             "error_y": {"type": "data", "symmetric": False,
                                         "array": np.clip(np.array(ind[key + "_hi"]) - v, 0,
                                                          None).tolist(),
                                         "arrayminus": np.clip(v - np.array(ind[key + "_lo"]), 0,
                                                               None).tolist()}})
            figures.append({"title": f"Sobol indices: {o}", "y_label": "index", "data": data,
                            "layout": {"barmode": "group"}})
        tables.append({"title": "Sobol indices", "columns": [
            "output", "parameter", "first order", "low", "high", "total", "low", "high"],
            "rows": rows})
    d = len(names)
    columns = min(d, 4)
    grid_rows = (d + columns - 1) // columns if d else 0
    for j, o in enumerate(study["outputs"]):
        if not len(outputs):
            break
        ok = np.isfinite(outputs[:, j])
        x, y = samples[ok][:SCATTER_POINTS], outputs[ok, j][:SCATTER_POINTS]
        data, layout = [], {"grid": {"rows": grid_rows, "columns": columns,
                                     "pattern": "independent"},
                            "height": 260 * grid_rows + 80, "showlegend": False}
        for i, n in enumerate(names):
            axis = "" if i == 0 else str(i + 1)
            data.append({"type": "scatter", "mode": "markers", "name": n,
                         "x": x[:, i].tolist(), "y": y.tolist(), "xaxis": "x" + axis,
                         "yaxis": "y" + axis, "marker": {"size": 3, "opacity": 0.5}})
            layout["xaxis" + axis] = {"title": {"text": f"{n} [{study['parameters'][i]['unit']}]"}}
        figures.append({"title": f"{o} against each parameter "
                                 f"({len(y)} of {int(ok.sum())} samples drawn)",
                        "data": data, "layout": layout})
    document = {"title": f"Parameter study: {study['file']}",
                "subtitle": (study["description"] or "") + f" Method {study['method']}, "
                            f"{len(outputs)} samples{' (--quick)' if quick else ''}, seed "
                            f"{study['seed']}.",
                "tables": tables, "figures": figures}
    _ehtm.write_report_page(document, path)


def _compare(ours, reference):
    ref_order = [g["group"] for g in reference]
    our_order = [g for g, _ in ours if g in ref_order]
    lines = ["**Against the published ranking** (" + ", ".join(
        f"{g['group']} {g['effect_pct']:g} %" for g in reference) + "):", ""]
    if our_order == ref_order:
        lines.append("Our ranking of these groups is the same: " + " > ".join(our_order) + ".")
    else:
        lines.append("Our ranking differs: ours " + " > ".join(our_order) + "; published " +
                     " > ".join(ref_order) + ".")
        for k, (a, b) in enumerate(zip(our_order, ref_order)):
            if a != b:
                lines.append(f"- place {k + 1}: ours {a}, published {b}")
    missing = [g for g in ref_order if g not in dict(ours)]
    if missing:
        lines.append("Not varied here: " + ", ".join(missing) + ".")
    return "\n".join(lines)


def _write_indices(study, indices, out_dir, names):
    csv_lines = ["output,parameter,first_order,first_order_low,first_order_high,total,"
                 "total_low,total_high"]
    md = ["# Sobol indices\n", f"{ESTIMATOR_NAMES[study['estimator']]}'s estimator on "
          f"Saltelli's design; {study['confidence']:g} bootstrap intervals "
          f"({study['bootstrap']} resamples).\n"]
    for o, ind in indices.items():
        md.append(f"## {o}\n")
        if "error" in ind:
            md.append(f"Not computed: {ind['error']}.\n")
            continue
        md.append("| parameter | first order | interval | total | interval |\n|---|---|---|---|---|")
        for i, n in enumerate(names):
            csv_lines.append(",".join([o, n] + [repr(ind[k][i]) for k in (
                "first", "first_lo", "first_hi", "total", "total_lo", "total_hi")]))
            md.append(f"| {n} | {_f(ind['first'][i])} | [{_f(ind['first_lo'][i])}, "
                      f"{_f(ind['first_hi'][i])}] | {_f(ind['total'][i])} | "
                      f"[{_f(ind['total_lo'][i])}, {_f(ind['total_hi'][i])}] |")
        md.append("")
    for name, text in (("indices.csv", "\n".join(csv_lines) + "\n"),
                       ("indices.md", "\n".join(md) + "\n")):
        write_atomic(os.path.join(out_dir, name), text)
    _plot(indices, names, os.path.join(out_dir, "indices.png"))


def prepare_plotting():
    """Imports matplotlib (a quarter of a second) and loads its fonts ahead
    of the plot, while other threads compute. Its object API only: no
    pyplot, no figure manager, nothing global."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=(1, 1))
    FigureCanvasAgg(fig)
    fig.text(0.5, 0.5, "0")
    fig.canvas.draw()


def _plot(indices, names, path):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    shown = [(o, ind) for o, ind in indices.items() if "error" not in ind]
    if not shown:
        return
    width, row = max(6, 0.6 * len(names) + 2), 2.6  # [in]
    fig = Figure(figsize=(width, row * len(shown)), dpi=110)
    canvas = FigureCanvasAgg(fig)
    axes = fig.subplots(len(shown), 1, squeeze=False)[:, 0]
    x = np.arange(len(names))
    for ax, (o, ind) in zip(axes, shown):
        for offset, key, label in ((-0.2, "first", "first order"), (0.2, "total", "total")):
            v = np.array(ind[key])
            err = np.array([v - np.array(ind[key + "_lo"]), np.array(ind[key + "_hi"]) - v])
            ax.bar(x + offset, v, 0.4, yerr=np.clip(err, 0, None), capsize=2, label=label)
        ax.set_title(o, fontsize=10)
        ax.set_xticks(x)
        ax.set_xticklabels(names, rotation=45, ha="right", fontsize=8)
        ax.grid(axis="y", alpha=0.3)
    axes[0].legend(fontsize=8)
    _layout(fig, axes, canvas.get_renderer(), row)
    # Level 1 of zlib: a third of the default's time, a slightly larger file.
    fig.savefig(path + ".part.png", pil_kwargs={"compress_level": 1})
    os.replace(path + ".part.png", path)


def _layout(fig, axes, renderer, row):
    """The margins that the titles and the rotated tick labels need,
    measured on their text alone (tight_layout measures the whole figure
    by drawing it, a third of the plot's time). Rows grow where long
    parameter names need it, so that each plot keeps 1.5 in."""
    to_in = 1.0 / fig.dpi

    def largest(texts, size):
        return max((size(t.get_window_extent(renderer)) for t in texts), default=0) * to_in

    below = largest([t for ax in axes for t in ax.get_xticklabels()], lambda b: b.height) + 0.15
    above = largest([ax.title for ax in axes], lambda b: b.height) + 0.15
    left = largest([t for ax in axes for t in ax.get_yticklabels()], lambda b: b.width) + 0.2
    row = max(row, above + below + 1.5)
    w = fig.get_size_inches()[0]
    h = row * len(axes)
    fig.set_size_inches(w, h)
    fig.subplots_adjust(left=min(left / w, 0.5), right=1 - 0.1 / w, top=1 - above / h,
                        bottom=below / h, hspace=(above + below) / (row - above - below))
