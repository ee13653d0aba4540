"""The Kistemaker report (ehtm kistemaker writes report.html) in a real
browser: Debian's headless Chromium over the DevTools protocol.

It loads from disk with no console error and no network request; its table
has the study's rows; its plots hold one line per row (and the reference);
the animation's slider at t = 1.5 s draws each arm's forearm turned from its
start by what the run's CSV says; and a screenshot at two times differs
where the forearm moved. A page that stops drawing fails all three.
"""

import csv
import io
import math
import os
import pathlib
import subprocess
import sys
import time

import pytest
from PIL import Image, ImageChops

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "support"))
from devtools import Browser  # noqa: E402

SOURCE = pathlib.Path(__file__).resolve().parents[2]
EHTM = os.environ.get("EHTM_BINARY", str(SOURCE / "build/apps/ehtm"))


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("kistemaker")
    subprocess.run(
        [EHTM, "kistemaker", "--quiet", "--out", str(out),
         "--protocol", str(SOURCE / "experiments/kistemaker2006/protocol.json"),
         "--source-model", str(SOURCE / "models/viva_female_arm.json"),
         "--target-model", str(SOURCE / "models/thums_v3_male_arm.json")],
        check=True, stdout=subprocess.DEVNULL, timeout=300)
    return out


@pytest.fixture(scope="module")
def page(study):
    with Browser() as browser:
        browser.open((study / "report.html").as_uri(),
                     ready="window.ehtmReport && window.ehtmReport.ready")
        yield browser


def table_rows(study):
    with open(study / "table.csv") as f:
        return list(csv.DictReader(f))


def angle_at(study, run, t):
    """The run's angle_deg at time t from its CSV (t on the output grid)."""
    with open(study / f"{run}.csv") as f:
        for row in csv.DictReader(f):
            if abs(float(row["t"]) - t) < 1e-9:
                return float(row["angle_deg"])
    raise AssertionError(f"{run}: no row at t = {t}")


FOREARM = """(() => {{
  const svg = document.querySelector('svg.arm-panel[data-row="{row}"]');
  const line = svg.querySelector('polyline.body[data-name="forearm"]');
  const p = line.getAttribute('points').trim().split(/\\s+/).map(s => s.split(',').map(Number));
  const r = svg.getBoundingClientRect();
  return {{points: p, box: [r.x + window.scrollX, r.y + window.scrollY, r.width, r.height],
           view: svg.viewBox.baseVal ? [svg.viewBox.baseVal.x, svg.viewBox.baseVal.y,
                                        svg.viewBox.baseVal.width] : null}};
}})()"""


def set_time(page, t):
    page.evaluate(f"""(() => {{
      const s = document.getElementById('time-slider');
      s.value = {t};
      s.dispatchEvent(new Event('input'));
    }})()""")


def forearm(page, row):
    return page.evaluate(FOREARM.format(row=row))


def drawn_angle_deg(f):
    (x0, y0), (x1, y1) = f["points"][0], f["points"][-1]
    return math.degrees(math.atan2(x1 - x0, y1 - y0))  # from straight down, screen y down


def test_loads_without_errors_or_requests(page, study):
    page.evaluate("1")  # collect what arrived
    assert page.errors() == []
    url = (study / "report.html").as_uri()
    # data: URLs are the page's own (plotly probes image formats with one).
    assert [u for u in page.requests() if u != url and not u.startswith("data:")] == []


def test_table_has_the_studys_rows(page, study):
    rows = table_rows(study)
    cells = page.evaluate("""Array.from(document.querySelectorAll('#tables table tbody tr'))
                             .map(tr => [tr.cells[0].textContent, tr.cells[1].textContent])""")
    assert cells == [[r["arm"], r["controller"]] for r in rows]


def test_plots_hold_a_line_per_row_and_the_reference(page, study):
    n = len(table_rows(study))
    counts = page.evaluate("window.ehtmReport.plots.map(d => d.data.length)")
    # angle (with the reference), angular velocity, STIM, activation, force
    assert counts == [n + 1, n, n, n, n]
    names = page.evaluate("document.getElementById('plot-0').data.map(t => t.name)")
    assert names[0] == "reference"
    assert names[1:] == [f"{r['arm']} {r['controller']}" for r in table_rows(study)]


def test_slider_draws_the_forearm_at_the_csvs_angle(page, study):
    for r in table_rows(study):
        row = f"{r['arm']} {r['controller']}"
        run = f"{r['arm']}_{r['controller']}"
        set_time(page, 0)
        start = drawn_angle_deg(forearm(page, row))
        set_time(page, 1.5)
        label = page.evaluate("document.getElementById('time-label').textContent")
        assert label == "1.500 s"
        turned = drawn_angle_deg(forearm(page, row)) - start
        expected = angle_at(study, run, 1.5) - angle_at(study, run, 0.0)
        assert abs(turned - expected) < 1.0, (row, turned, expected)


def test_play_moves_the_arm_on_its_own(page, study):
    row = "viva_female lambda"
    set_time(page, 0)
    start = forearm(page, row)["points"]
    page.evaluate("document.getElementById('speed').value = '1';"
                  "document.getElementById('play').click()")
    time.sleep(1.0)
    page.evaluate("document.getElementById('play').click()")  # pause
    t = float(page.evaluate("document.getElementById('time-label').textContent").split()[0])
    assert 0.3 < t < 3.0  # about the wall time passed, at 1x
    assert forearm(page, row)["points"] != start
    label = page.evaluate("document.getElementById('time-label').textContent")
    time.sleep(0.3)
    assert page.evaluate("document.getElementById('time-label').textContent") == label  # paused


def test_screenshots_differ_where_the_forearm_moved(page, study):
    row = "viva_female lambda"
    shots, tips = [], []
    for t in (0.0, 1.5):
        set_time(page, t)
        f = forearm(page, row)
        page.evaluate(f"document.querySelector('svg.arm-panel[data-row=\"{row}\"]')"
                      ".scrollIntoView()")
        f = forearm(page, row)
        x, y, w, h = f["box"]
        shots.append(Image.open(io.BytesIO(page.screenshot((x, y, w, h)))).convert("RGB"))
        # The forearm's tip in the shot's pixels (viewBox square, fitted).
        vx, vy, vw = f["view"]
        scale = min(w, h) / vw
        ox, oy = (w - vw * scale) / 2, (h - vw * scale) / 2
        tx, ty = f["points"][-1]
        tips.append((ox + (tx - vx) * scale, oy + (ty - vy) * scale))
    diff = ImageChops.difference(shots[0], shots[1]).convert("L")
    if os.environ.get("EHTM_KEEP_SHOTS"):
        for k, shot in enumerate(shots):
            shot.save(os.path.join(os.environ["EHTM_KEEP_SHOTS"], f"shot{k}.png"))
        print(tips)
    for tx, ty in tips:
        box = (int(tx) - 6, int(ty) - 6, int(tx) + 7, int(ty) + 7)
        assert diff.crop(box).getbbox() is not None, f"nothing changed at the tip {tx, ty}"
    # Far from the arm (the panel's bottom-left corner) nothing changed.
    w, h = diff.size
    assert diff.crop((2, h - 20, 20, h - 2)).getbbox() is None


# ehtm report RUN.csv ... --model M: runs side by side ------------------------

@pytest.fixture(scope="module")
def runs_page(tmp_path_factory):
    out = tmp_path_factory.mktemp("runs")
    model = str(SOURCE / "models/viva_female_arm.json")
    names = ["flexion_step", "lambda_hold_90deg_viva"]
    for name in names:
        subprocess.run([EHTM, "simulate", "--model", model, "--protocol",
                        str(SOURCE / f"experiments/examples/{name}.json"),
                        "--out", str(out / f"{name}.csv")],
                       check=True, capture_output=True, timeout=120)
    subprocess.run([EHTM, "report", *[str(out / f"{n}.csv") for n in names], "--model", model,
                    "--out", str(out / "runs.html")], check=True, capture_output=True,
                   timeout=120)
    with Browser() as browser:
        browser.open((out / "runs.html").as_uri(),
                     ready="window.ehtmReport && window.ehtmReport.ready")
        yield browser, out, names


def test_runs_page_draws_each_run(runs_page):
    page, out, names = runs_page
    assert page.evaluate("window.ehtmReport.plots.map(d => d.data.length)") == [2] * 5
    panels = page.evaluate("Array.from(document.querySelectorAll('svg.arm-panel'))"
                           ".map(s => s.dataset.row)")
    assert panels == names
    for name in names:
        set_time(page, 0)
        start = drawn_angle_deg(forearm(page, name))
        set_time(page, 0.5)
        turned = drawn_angle_deg(forearm(page, name)) - start
        expected = angle_at(out, name, 0.5) - angle_at(out, name, 0.0)
        assert abs(turned - expected) < 1.0, (name, turned, expected)
    page.evaluate("1")
    assert page.errors() == []


# ehtm.study's report.html: the indices with their intervals, the scatters ----

def test_study_page_shows_the_indices_and_their_intervals(tmp_path):
    from ehtm import study
    out = tmp_path / "out"
    r = study.run_study(str(SOURCE / "tests/data/ishigami_study.json"), str(out), workers=2,
                        progress=False, log=lambda line: None)
    with Browser() as page:
        page.open((out / "report.html").as_uri(),
                  ready="window.ehtmReport && window.ehtmReport.ready")
        figures = page.evaluate("""Array.from(document.querySelectorAll('#figures > div.plot'))
                                   .map(d => d.data.map(t => ({type: t.type, y: t.y,
                                        plus: t.error_y ? t.error_y.array : null,
                                        minus: t.error_y ? t.error_y.arrayminus : null})))""")
        page.evaluate("1")
        assert page.errors() == []
    ind = r["indices"]["y"]
    bars, scatter = figures
    for trace, key in zip(bars, ("first", "total")):
        assert trace["type"] == "bar"
        for i in range(3):
            assert trace["y"][i] == pytest.approx(ind[key][i], abs=1e-12)
            assert trace["y"][i] + trace["plus"][i] == pytest.approx(ind[key + "_hi"][i],
                                                                      abs=1e-12)
            assert trace["y"][i] - trace["minus"][i] == pytest.approx(ind[key + "_lo"][i],
                                                                       abs=1e-12)
    assert [t["type"] for t in scatter] == ["scatter"] * 3  # one per parameter
    assert len(scatter[0]["y"]) == min(1000, len(r["rows"]))
