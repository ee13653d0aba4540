// _ehtm: the C++ library for Python (pybind11). Thin: every input goes through
// the formats' own field tables (a dict is converted to JSON and read as a
// file is), every number comes from the same library calls as the CLI. The
// GIL is released while C++ simulates. The pure-Python layer (ehtm/__init__.py)
// gives the results their shape (numpy arrays, runs, DataFrames) and raises
// SimulationError with the partial run.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "arm/arm_model.h"
#include "arm/arm_outputs.h"
#include "arm/arm_protocol.h"
#include "arm/torque_angle.h"
#include "common/field_table.h"
#include "common/input_error.h"
#include "common/input_file.h"
#include "common/interrupt.h"
#include "common/output_file.h"
#include "common/simulation_error.h"
#include "control/muscle_columns.h"
#include "experiment/formats.h"
#include "experiment/isometric_study.h"
#include "experiment/kistemaker_study.h"
#include "experiment/reach_study.h"
#include "experiment/reflex_study.h"
#include "experiment/scores.h"
#include "experiment/tuning.h"
#include "multibody/model_file.h"
#include "multibody/model_geometry.h"
#include "multibody/model_run.h"
#include "muscle/contraction_dynamics.h"
#include "muscle/muscle_file.h"
#include "muscle/muscle_model.h"
#include "optimise/eps_file.h"
#include "optimise/equilibrium_search.h"
#include "optimise/model_equilibrium.h"
#include "optimise/transfer.h"
#include "report/arm_report.h"
#include "report/report_page.h"
#include "sim/single_muscle.h"

namespace py = pybind11;

namespace {
// A Kistemaker sample's outputs beside its score's columns.
constexpr const char* kFinalAngle = "final_angle_deg";
constexpr const char* kPeakForce = "peak_muscle_force_N";
}  // namespace
using nlohmann::json;

namespace ehtm {
namespace {

// A Python value as JSON, for the field tables: dicts (str keys), lists and
// tuples, numpy arrays (as nested lists), bools, ints, floats (NaN kept, so
// that the table rejects it by name), str, None. Anything else is an input
// error naming where it was.
// A str as UTF-8; InputError naming `where` for text that has none (lone
// surrogates).
std::string utf8(const py::handle& h, const std::string& where) {
  try {
    return h.cast<std::string>();
  } catch (const py::error_already_set&) {
    throw InputError(where +
                     ": a string that is not valid Unicode text (a lone surrogate)");
  } catch (const py::cast_error&) {
    throw InputError(where + ": a string that is not valid Unicode text");
  }
}

json toJsonAt(const py::handle& h, const std::string& where, int depth) {
  // A self-containing dict or list recurses until here; so does absurd nesting.
  if (depth > kMaxJsonDepth)
    throw InputError(where + ": nested deeper than " + std::to_string(kMaxJsonDepth) +
                     " levels (or a dict or list that contains itself)");
  if (h.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(h)) return h.cast<bool>();
  if (py::isinstance<py::int_>(h)) {
    try {
      return h.cast<long long>();
    } catch (const py::cast_error&) {
      throw InputError(where + ": the integer " +
                       py::repr(h).cast<std::string>().substr(0, 40) +
                       " does not fit 64 bits");
    }
  }
  if (py::isinstance<py::float_>(h)) return h.cast<double>();
  if (py::isinstance<py::str>(h)) return utf8(h, where);
  if (py::isinstance<py::dict>(h)) {
    json out = json::object();
    for (const auto& item : h.cast<py::dict>()) {
      if (!py::isinstance<py::str>(item.first))
        throw InputError(where + ": a key is not a string: " +
                         py::repr(item.first).cast<std::string>().substr(0, 80));
      const std::string key = utf8(item.first, where);
      out[key] = toJsonAt(item.second, where + "." + key, depth + 1);
    }
    return out;
  }
  if (py::isinstance<py::array>(h)) return toJsonAt(h.attr("tolist")(), where, depth);
  if (py::isinstance<py::list>(h) || py::isinstance<py::tuple>(h)) {
    json out = json::array();
    for (const auto& v : h) out.push_back(toJsonAt(v, where, depth + 1));
    return out;
  }
  if (py::hasattr(h, "__float__") && py::hasattr(h, "dtype"))  // numpy scalars
    return h.attr("__float__")().cast<double>();
  throw InputError(where + ": a " +
                   py::str(h.get_type().attr("__name__")).cast<std::string>() +
                   " cannot be read (expected a number, string, bool, list or dict)");
}

json toJson(const py::handle& h, const std::string& where) {
  return toJsonAt(h, where, 0);
}

// While C++ runs: the GIL released, and (on Python's main thread) Ctrl-C
// turned into a request the run loops poll (common/interrupt.h), which ends
// the call with KeyboardInterrupt; Python's own handler is back afterwards.
class CppCall {
 public:
  CppCall() {
    clearInterrupt();
    main_thread_ = PyGILState_Check() &&
                   py::module_::import("threading")
                       .attr("current_thread")()
                       .is(py::module_::import("threading").attr("main_thread")());
    if (main_thread_) {
      struct sigaction action {};
      action.sa_handler = [](int) { requestInterrupt(); };
      sigemptyset(&action.sa_mask);
      ::sigaction(SIGINT, &action, &previous_);
    }
    release_.emplace();
  }
  ~CppCall() {
    release_.reset();
    if (main_thread_) ::sigaction(SIGINT, &previous_, nullptr);
  }
  CppCall(const CppCall&) = delete;
  CppCall& operator=(const CppCall&) = delete;

 private:
  bool main_thread_{false};
  struct sigaction previous_ {};
  std::optional<py::gil_scoped_release> release_;
};

// A path (str) is read as a file; a dict through the same table, named `what`.
json inputJson(const py::object& source, const std::string& what, std::string* context) {
  if (py::isinstance<py::str>(source)) {
    *context = source.cast<std::string>();
    return readJsonFile(*context);
  }
  if (py::isinstance<py::dict>(source)) {
    *context = what + " (dict)";
    return toJson(source, *context);
  }
  if (py::isinstance<py::list>(source)) {
    *context = what + " (list)";
    return toJson(source, *context);
  }
  throw InputError(what + ": expected a file path (str), a dict or a list, got a " +
                   py::str(source.get_type().attr("__name__")).cast<std::string>());
}

// The optimisation's fields from keyword arguments, quiet, on `threads`.
SearchOptions searchOptionsOf(const py::dict& options, int threads) {
  SearchOptions s;
  searchTable().read(toJson(options, "find_equilibria"), s, "find_equilibria");
  s.threads = threads;
  s.quiet = true;
  return s;
}

// The equilibrium file's content, with all_verified and evaluations.
py::object searchReportDict(const SearchReport& r) {
  json out = epsToJson(r.eps);
  out["all_verified"] = r.all_verified;
  out["evaluations"] = r.evaluations;
  return py::module_::import("json").attr("loads")(out.dump());
}

// A Kistemaker protocol from a path or a dict; `context` names it.
KistemakerProtocol kistemakerProtocolOf(const py::object& source, std::string* context) {
  return kistemakerProtocolFromJson(inputJson(source, "Kistemaker protocol", context),
                                    *context);
}

// A sampled signal from Python: equal lengths, at least one sample, finite,
// increasing times.
Signal signal(const char* function, const char* name, const std::vector<double>& t,
              const std::vector<double>& v) {
  const std::string ctx = std::string(function) + ": " + name;
  if (t.empty() || t.size() != v.size())
    throw InputError(ctx + ": t and values must have one equal, non-zero length");
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(v[i]))
      throw InputError(ctx + ": sample " + std::to_string(i) + " is not finite");
    if (i > 0 && !(t[i] > t[i - 1]))
      throw InputError(ctx + ": times must increase (sample " + std::to_string(i) + ")");
  }
  return Signal{t, v};
}

void window(const char* function, double from_s, double to_s) {
  if (!(std::isfinite(from_s) && std::isfinite(to_s) && from_s <= to_s))
    throw InputError(std::string(function) +
                     ": the window [from_s, to_s] must be finite and ordered");
}

// Column c of a table of rows (a TimeSeries, a GeometryTable) as an array.
template <class Table>
py::array_t<double> column(const Table& s, std::size_t c) {
  py::array_t<double> a(static_cast<py::ssize_t>(s.rows.size()));
  auto v = a.mutable_unchecked<1>();
  for (std::size_t i = 0; i < s.rows.size(); ++i)
    v(static_cast<py::ssize_t>(i)) = s.rows[i][c];
  return a;
}

// A time series as {column: array}, with the run's stats.
// A model file as read (multibody/model_file.h): an OpenSim model with its
// muscles as EHTMs (MODEL.ehtm.json's overrides applied), or the elbow format.
using ReadModel = ModelFile;

py::dict seriesDict(const TimeSeries& s, const SimulationStats& stats) {
  py::dict columns;
  for (std::size_t c = 0; c < s.columns.size(); ++c)
    columns[py::str(s.columns[c])] = column(s, c);
  py::dict out;
  out["columns"] = columns;
  out["order"] = s.columns;
  out["failed"] = stats.failed;
  out["failure"] = stats.failure;
  out["time_s"] = stats.simulated_time_s;
  out["steps"] = stats.steps;
  out["realizations"] = stats.realizations;
  out["accuracy"] = stats.accuracy;
  out["wall_time_s"] = stats.wall_time_s;
  return out;
}

std::vector<double> flat(
    const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
  return std::vector<double>(a.data(), a.data() + a.size());
}

py::dict muscleForces(
    const MuscleModel& m,
    py::array_t<double, py::array::c_style | py::array::forcecast> l_CE,
    py::array_t<double, py::array::c_style | py::array::forcecast> l_MTU,
    py::array_t<double, py::array::c_style | py::array::forcecast> v_MTU,
    py::array_t<double, py::array::c_style | py::array::forcecast> q) {
  const std::vector<double> a = flat(l_CE), b = flat(l_MTU), c = flat(v_MTU), d = flat(q);
  if (b.size() != a.size() || c.size() != a.size() || d.size() != a.size())
    throw InputError(
        "Muscle.forces: l_CE, l_MTU, v_MTU and q must broadcast to one shape");
  for (const auto& [name, values] :
       {std::pair{"l_CE", &a}, {"l_MTU", &b}, {"v_MTU", &c}, {"q", &d}}) {
    for (double x : *values) {
      if (!std::isfinite(x))
        throw InputError(std::string("Muscle.forces: ") + name +
                         " holds a non-finite value");
    }
  }
  const char* names[] = {"v_CE", "F_isom", "F_CE", "F_PEE", "F_SEE", "F_SDE", "F_MTU"};
  std::vector<py::array_t<double>> out;
  for (int k = 0; k < 7; ++k) out.emplace_back(static_cast<py::ssize_t>(a.size()));
  {
    CppCall cpp;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const ContractionResult r = contractionDynamics(m, {a[i], b[i], c[i], d[i]});
      const double values[] = {r.v_CE,  r.F_isom, r.F_CE, r.F_PEE,
                               r.F_SEE, r.F_SDE,  r.F_MTU};
      for (int k = 0; k < 7; ++k) out[k].mutable_data()[i] = values[k];
    }
  }
  py::dict result;
  for (int k = 0; k < 7; ++k) result[names[k]] = out[k];
  return result;
}

// A study sample's protocol, equilibria and row, read and checked.
struct StudySample {
  KistemakerProtocol protocol;
  EquilibriumSet eps;
  std::size_t row_index;
  const ControllerRow& row() const { return protocol.controllers[row_index]; }
};
StudySample studySample(const py::object& protocol_source, const ArmModel& arm,
                        const py::object& eps_source, const std::string& row_name) {
  std::string context, eps_context;
  StudySample s{kistemakerProtocolFromJson(
                    inputJson(protocol_source, "protocol", &context), context),
                {},
                0};
  s.eps =
      epsFromJson(inputJson(eps_source, "equilibria", &eps_context), arm, eps_context);
  const ControllerRow* row = findRow(s.protocol, row_name);
  if (row == nullptr)
    throw InputError(context + ": no controller row named '" + row_name + "'");
  s.row_index = static_cast<std::size_t>(row - s.protocol.controllers.data());
  return s;
}

}  // namespace
}  // namespace ehtm

PYBIND11_MODULE(_ehtm, m) {
  using namespace ehtm;
  m.doc() = "ehtm-arm's C++ library (use the `ehtm` package)";
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  // A failed simulation is ehtm.SimulationError (reason, time_s, run None
  // where no partial run comes with it); an interrupted one KeyboardInterrupt.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const SimulationError& e) {
      py::object error = py::module_::import("ehtm").attr("SimulationError");
      PyErr_SetObject(error.ptr(), error(e.what(), e.time_s(), py::none()).ptr());
    } catch (const Interrupted&) {
      PyErr_SetNone(PyExc_KeyboardInterrupt);
    }
  });

  py::class_<MuscleModel>(m, "MuscleModel")
      .def_static("from_source",
                  [](const py::object& source) {
                    std::string context;
                    const json j = inputJson(source, "Muscle", &context);
                    return MuscleModel(muscleParametersFromJson(j, context), context);
                  })
      .def("to_dict",
           [](const MuscleModel& self) {
             return py::module_::import("json").attr("loads")(
                 muscleParametersToJson(self.params()).dump());
           })
      .def("forces", &muscleForces);

  m.def("simulate_muscle", [](const MuscleModel& muscle, const py::dict& settings) {
    SingleMuscleProtocol protocol;
    singleMuscleTable().read(toJson(settings, "simulate_muscle"), protocol,
                             "simulate_muscle");
    TimeSeries s;
    for (const char* c = singleMuscleCsvHeader(); *c;) {
      const char* end = c;
      while (*end && *end != ',') ++end;
      s.columns.emplace_back(c, end);
      c = *end ? end + 1 : end;
    }
    SimulationStats stats;
    {
      CppCall cpp;
      stats = runSingleMuscle(muscle.params(), protocol, [&](const SingleMuscleRow& r) {
        std::vector<double> values = rowValues(r);
        requireFinite(values, s.columns, "simulate_muscle");
        s.rows.push_back(std::move(values));
      });
    }
    return seriesDict(s, stats);
  });

  // Report pages (report/report_page.h): a document from Python (the
  // parameter study's), or arm runs with their models.
  m.def("write_report_page", [](const py::object& document, const std::string& path) {
    const json doc = toJson(document, "report document");
    CppCall cpp;
    writeReportPage(doc, path);
  });
  m.def("write_runs_report", [](const py::list& runs, const std::string& path,
                                const py::object& extra, double frame_step_s,
                                int plot_points) {
    // runs: (name, ArmModel, {"order": [...], "columns": {name: array}}) each
    std::vector<TimeSeries> series;
    series.reserve(runs.size());
    std::vector<ReportRun> report;
    for (const auto& item : runs) {
      const py::tuple r = item.cast<py::tuple>();
      const std::string name = r[0].cast<std::string>();
      const ArmModel& model = r[1].cast<const ArmModel&>();
      const py::dict result = r[2].cast<py::dict>();
      TimeSeries s;
      s.columns = result["order"].cast<std::vector<std::string>>();
      const py::dict columns = result["columns"].cast<py::dict>();
      std::vector<std::vector<double>> values;
      for (const std::string& c : s.columns)
        values.push_back(flat(
            columns[py::str(c)]
                .cast<py::array_t<double, py::array::c_style | py::array::forcecast>>()));
      const std::size_t n = values.empty() ? 0 : values.front().size();
      for (std::size_t i = 0; i < n; ++i) {
        std::vector<double> row;
        for (std::size_t c = 0; c < values.size(); ++c) {
          if (values[c].size() != n)
            throw InputError(name + ": its columns differ in length");
          if (!std::isfinite(values[c][i]))
            throw InputError(name + ": column " + s.columns[c] + " row " +
                             std::to_string(i) + " is not a finite number");
          row.push_back(values[c][i]);
        }
        s.rows.push_back(std::move(row));
      }
      series.push_back(std::move(s));
      report.push_back({name, &model, &series.back()});
    }
    json doc = toJson(extra, "report");
    {
      CppCall cpp;
      const json parts =
          armRunsReport(report, std::nullopt, ReportSettings{frame_step_s, plot_points});
      for (const auto& [key, value] : parts.items()) doc[key] = value;
      writeReportPage(doc, path);
    }
  });

  py::class_<ReadModel>(m, "MultibodyModel")
      .def_static("from_file",
                  [](const std::string& path) { return readModelFile(path); })
      .def_property_readonly("source", [](const ReadModel& r) { return r.model.source; })
      .def_property_readonly("coordinates",
                             [](const ReadModel& r) {
                               py::list out;
                               for (const Coordinate& c : r.model.coordinates) {
                                 py::dict d;
                                 d["name"] = c.name;
                                 d["kind"] = c.kind == CoordinateKind::kRotational
                                                 ? "rotational"
                                                 : "translational";
                                 d["default"] = c.default_value;
                                 d["range"] = py::make_tuple(c.range_min, c.range_max);
                                 d["locked"] = c.locked;
                                 out.append(d);
                               }
                               return out;
                             })
      .def_property_readonly("muscle_names",
                             [](const ReadModel& r) {
                               std::vector<std::string> names;
                               for (const ModelMuscle& mu : r.model.muscles)
                                 names.push_back(mu.name);
                               return names;
                             })
      .def("geometry",
           [](const ReadModel& r,
              const py::array_t<double, py::array::c_style | py::array::forcecast>&
                  postures) {
             const std::size_t n = r.model.coordinates.size();
             if (postures.ndim() != 2 || static_cast<std::size_t>(postures.shape(1)) != n)
               throw InputError(
                   "Model.geometry: postures: expected one value per coordinate (" +
                   std::to_string(n) + ") in each row");
             if (static_cast<std::size_t>(postures.shape(0)) > kMaxPostures)
               throw InputError("Model.geometry: at most " +
                                std::to_string(kMaxPostures) + " postures");
             std::vector<std::vector<double>> q(
                 static_cast<std::size_t>(postures.shape(0)));
             for (std::size_t i = 0; i < q.size(); ++i)
               for (std::size_t c = 0; c < n; ++c) {
                 const double v = postures.at(static_cast<py::ssize_t>(i),
                                              static_cast<py::ssize_t>(c));
                 if (!std::isfinite(v))
                   throw InputError("Model.geometry: posture " + std::to_string(i + 1) +
                                    ", " + r.model.coordinates[c].name +
                                    ": not a finite number");
                 q[i].push_back(v);
               }
             GeometryTable t;
             {
               CppCall cpp;
               t = modelGeometry(r.model, q);
             }
             py::dict out;
             for (std::size_t c = 0; c < t.columns.size(); ++c)
               out[py::str(t.columns[c])] = column(t, c);
             return out;
           })
      .def("find_equilibria",
           [](const ReadModel& r, const py::object& postures_source,
              const py::dict& options, int threads) {
             std::string context;
             const std::vector<NamedPosture> postures = postureListFromJson(
                 inputJson(postures_source, "postures", &context), context);
             const SearchOptions s = searchOptionsOf(options, threads);
             SearchReport report;
             {
               CppCall cpp;
               report = findModelEquilibria(r.model, r.muscles, postures, s, context);
             }
             return searchReportDict(report);
           })
      .def("reach",
           [](const ReadModel& r, const py::object& protocol_source,
              const std::string& out_dir, int threads) {
             std::string context;
             const ReachProtocol p = reachProtocolFromJson(
                 inputJson(protocol_source, "reach protocol", &context), context);
             ReachOptions o;
             o.out_dir = out_dir;
             o.threads = threads;
             o.quiet = true;
             ReachResult result;
             {
               CppCall cpp;
               result = runReachStudy(r, p, o);
             }
             py::list records;
             const std::vector<ReachColumn> columns = reachColumns(result);
             py::dict runs;
             for (const ReachRowResult& row : result.rows) {
               py::dict rec;
               rec["controller"] = row.row.label();
               rec["type"] = controllerTypeName(row.row.type);
               rec["command"] = commandFormNames().name(row.row.command);
               const std::vector<double> values = reachValues(result, row.score);
               for (std::size_t c = 0; c < columns.size(); ++c)
                 rec[py::str(columns[c].name)] = values[c];
               records.append(rec);
               py::dict run;
               run["t"] = row.coordinate_deg.front().t;
               for (std::size_t i = 0; i < result.coordinates.size(); ++i) {
                 run[py::str(result.coordinates[i] + "_deg")] =
                     row.coordinate_deg[i].value;
                 run[py::str(result.coordinates[i] + "_deg_s")] =
                     row.speed_deg_s[i].value;
               }
               runs[py::str(row.row.label())] = run;
             }
             py::dict reference;
             reference["t"] = result.reference_deg.front().t;
             for (std::size_t i = 0; i < result.coordinates.size(); ++i)
               reference[py::str(result.coordinates[i] + "_deg")] =
                   result.reference_deg[i].value;
             const py::object eps =
                 py::module_::import("json").attr("loads")(epsToJson(result.eps).dump());
             return py::make_tuple(records, runs, reference, eps, result.markdown);
           })
      .def("simulate", [](const ReadModel& r, const py::object& protocol_source) {
        std::string context;
        const json j = inputJson(protocol_source, "protocol", &context);
        const ModelProtocol protocol = modelProtocolFromJson(j, r.model, context);
        TimeSeries series;
        series.columns = modelRunColumns(r.model);
        SimulationStats stats;
        {
          CppCall cpp;
          stats =
              runModel(r.model, r.muscles, protocol, [&](const std::vector<double>& row) {
                requireFinite(row, series.columns, "the run of " + r.model.source);
                series.rows.push_back(row);
              });
        }
        return seriesDict(series, stats);
      });

  py::class_<ArmModel>(m, "ArmModel")
      .def_static("from_source",
                  [](const py::object& source) {
                    std::string context;
                    const json j = inputJson(source, "Arm", &context);
                    return armModelFromJson(j, context);
                  })
      .def_readonly("name", &ArmModel::name)
      .def_property_readonly("muscle_ids",
                             [](const ArmModel& a) {
                               std::vector<std::string> ids;
                               for (const ArmMuscle& mu : a.muscles) ids.push_back(mu.id);
                               return ids;
                             })
      .def("simulate",
           [](const ArmModel& arm, const py::object& protocol_source) {
             std::string context;
             const json j = inputJson(protocol_source, "protocol", &context);
             const ArmProtocol protocol = armProtocolFromJson(j, arm, context);
             ArmRun run;
             const auto start = std::chrono::steady_clock::now();
             {
               CppCall cpp;
               run = simulateArm(arm, protocol);
             }
             const std::chrono::duration<double> call =
                 std::chrono::steady_clock::now() - start;
             py::dict out = seriesDict(run.series, run.stats);
             out["cpp_call_s"] =
                 call.count();  // the library call, system set-up included
             return out;
           })
      .def("torque_angle", [](const ArmModel& arm) {
        std::vector<TorqueAngleRow> rows;
        {
          CppCall cpp;
          const TorqueAngleRange r;
          rows = torqueAngle(arm, r.from_deg, r.to_deg, r.step_deg);
        }
        py::dict out;
        std::vector<double> angle, flex, ext;
        for (const TorqueAngleRow& r : rows) {
          angle.push_back(r.angle_deg);
          flex.push_back(r.flexor_torque_N_m);
          ext.push_back(r.extensor_torque_N_m);
        }
        out["angle_deg"] = py::array_t<double>(angle.size(), angle.data());
        out["flexor_torque_N_m"] = py::array_t<double>(flex.size(), flex.data());
        out["extensor_torque_N_m"] = py::array_t<double>(ext.size(), ext.data());
        return out;
      });

  m.def("find_equilibria", [](const ArmModel& arm, const std::vector<double>& angles_deg,
                              const py::dict& options, int threads) {
    const SearchOptions s = searchOptionsOf(options, threads);
    SearchReport r;
    {
      CppCall cpp;
      r = findEquilibria(arm, angles_deg, s, "find_equilibria: angles_deg");
    }
    return searchReportDict(r);
  });

  m.def("kistemaker", [](const py::object& protocol_source, const ArmModel& source,
                         const ArmModel& target, const std::string& out_dir,
                         bool reoptimise, int threads) {
    std::string context;
    const KistemakerProtocol p = kistemakerProtocolOf(protocol_source, &context);
    KistemakerStudyOptions o;
    o.out_dir = out_dir;
    o.reoptimise = reoptimise;
    o.threads = threads;
    KistemakerStudyResult r;
    {
      CppCall cpp;
      r = runKistemakerStudy(p, source, target, o);
    }
    py::list records;
    py::dict series;
    for (const KistemakerArmResult& arm : r.arms) {
      for (const KistemakerControllerResult& c : arm.runs) {
        py::dict rec;
        rec["arm"] = arm.label;
        rec["controller"] = c.controller.label();
        rec["type"] = controllerTypeName(c.controller.type);
        rec["command"] = commandFormNames().name(c.controller.command);
        rec["mse_deg2"] = c.score.mse_deg2;
        rec["paper_mse_deg2"] = c.paper_mse_deg2;
        rec["peak_velocity_deg_s"] = c.score.peak_velocity_deg_s;
        rec["settling_time_s"] = c.score.settling_time_s;
        records.append(rec);
        series[py::str(arm.label + "_" + c.controller.label())] =
            seriesDict(c.series, c.run.stats);
      }
    }
    return py::make_tuple(records, series, r.markdown);
  });

  // The names of a Kistemaker protocol's rows, in its order (the protocol read
  // and checked whole).
  m.def("kistemaker_row_labels", [](const py::object& protocol_source) {
    std::string context;
    std::vector<std::string> labels;
    for (const ControllerRow& row :
         kistemakerProtocolOf(protocol_source, &context).controllers)
      labels.push_back(row.label());
    return labels;
  });

  // One sample of a parameter study (ehtm.study): a Kistemaker row on an arm,
  // its scores as a dict; a failed run is reported, not raised.
  m.def("kistemaker_sample", [](const py::object& protocol_source, const ArmModel& arm,
                                const py::object& eps_source, const std::string& row_name,
                                double stimulation_scale, double elbow_load_N_m,
                                bool muscle_forces) {
    const StudySample sample = studySample(protocol_source, arm, eps_source, row_name);
    const KistemakerProtocol& p = sample.protocol;
    const EquilibriumSet& eps = sample.eps;
    const ControllerRow* row = &sample.row();
    double peak_force = NAN;
    KistemakerRun run;
    {
      CppCall cpp;
      std::function<void(const ArmSystem&, const SimTK::State&)> forces;
      if (muscle_forces) {
        peak_force = 0.0;
        forces = [&](const ArmSystem& a, const SimTK::State& s) {
          for (int i = 0; i < a.muscleCount(); ++i)
            peak_force = std::max(peak_force, a.muscle(i).outputs(s).forces.F_MTU);
        };
      }
      run = runKistemaker(arm, eps, *row, p, forces, {stimulation_scale, elbow_load_N_m});
    }
    py::dict out;
    out["failed"] = run.stats.failed;
    out["failure"] = run.stats.failure;
    out["time_s"] = run.stats.simulated_time_s;
    if (run.stats.failed) return out;
    for (const ScoreColumn& c :
         scoreColumns(scoreRun(run, referenceSignal(p), p), p.switch_times_s.size()))
      out[py::str(c.name)] = c.value;
    out[kFinalAngle] = run.angle_deg.value.back();
    out[kPeakForce] = peak_force;
    return out;
  });
  // What kistemaker_sample checks before its run (a study's parameter
  // paths, checked at their midpoints), without the run.
  m.def("kistemaker_check", [](const py::object& protocol_source, const ArmModel& arm,
                               const py::object& eps_source, const std::string& row_name,
                               double stimulation_scale, double elbow_load_N_m) {
    const StudySample sample = studySample(protocol_source, arm, eps_source, row_name);
    CppCall cpp;
    checkKistemaker(arm, sample.eps, sample.row(), sample.protocol,
                    {stimulation_scale, elbow_load_N_m});
  });
  // Asks whatever C++ runs, on any thread, to stop (ehtm.study's Ctrl-C,
  // which its main thread takes while a worker thread searches).
  m.def("request_interrupt", [] { requestInterrupt(); });
  // The source arm's equilibria of a protocol, from (or into) the C++ cache
  // in out_dir: the one equilibrium cache, keyed on what made it.
  m.def("kistemaker_equilibria",
        [](const py::object& protocol_source, const ArmModel& arm,
           const std::string& out_dir, int threads) {
          std::string context;
          const KistemakerProtocol p = kistemakerProtocolOf(protocol_source, &context);
          KistemakerStudyOptions o;
          o.out_dir = out_dir;
          o.threads = threads;
          EquilibriumSet eps;
          {
            CppCall cpp;
            if (!out_dir.empty()) makeOutputFolder(out_dir);
            eps = kistemakerSourceEquilibria(p, arm, o);
          }
          return py::module_::import("json").attr("loads")(epsToJson(eps).dump());
        });
  // What kistemaker_sample reports for a protocol: the study's outputs.
  m.def("kistemaker_sample_outputs", [](const py::object& protocol_source) {
    std::string context;
    const KistemakerProtocol p = kistemakerProtocolOf(protocol_source, &context);
    std::vector<std::string> names = scoreColumnNames(p.switch_times_s.size());
    names.insert(names.end(), {kFinalAngle, kPeakForce});
    return names;
  });

  m.def("tune", [](const py::object& protocol_source, const ArmModel& source,
                   const ArmModel& target, const std::string& out_dir, bool reoptimise,
                   int threads) {
    std::string context;
    const KistemakerProtocol p = kistemakerProtocolOf(protocol_source, &context);
    TuningOptions o;
    o.context = context;
    o.study.out_dir = out_dir;
    o.study.reoptimise = reoptimise;
    o.study.threads = threads;
    TuningResult r;
    {
      CppCall cpp;
      r = tuneKistemaker(p, source, target, o);
    }
    py::list records;
    for (const TunedRow& row : r.rows) {
      for (const auto& [arm, stage, score] :
           {std::tuple{p.source_arm.label, "before", &row.source_before},
            {p.source_arm.label, "after", &row.source_after},
            {p.target_arm.label, "before", &row.target_before},
            {p.target_arm.label, "after", &row.target_after}}) {
        py::dict rec;
        rec["row"] = row.before.label();
        rec["arm"] = arm;
        rec["stage"] = stage;
        rec["mse_deg2"] = score->mse_deg2;
        rec["peak_velocity_deg_s"] = score->peak_velocity_deg_s;
        rec["settling_time_s"] = score->settling_time_s;
        records.append(rec);
      }
    }
    const py::object loads = py::module_::import("json").attr("loads");
    return py::make_tuple(records, loads(kistemakerProtocolToJson(r.tuned).dump()),
                          r.evaluations, r.wall_time_s, r.markdown);
  });

  m.def("transfer", [](const ArmModel& from, const py::object& eps_source,
                       const ArmModel& to, const py::dict& settings) {
    std::string context;
    const json j = inputJson(eps_source, "equilibrium file", &context);
    const EquilibriumSet eps = epsFromJson(j, from, context);
    const TransferSettings t =
        transferTable().read(toJson(settings, "transfer"), "transfer");
    TransferResult r;
    {
      CppCall cpp;
      r = transferEquilibria(from, eps, to, t);
    }
    json out = epsToJson(r.eps);
    out["angle_error_deg"] = r.angle_error_deg;
    return py::module_::import("json").attr("loads")(out.dump());
  });

  m.def("isometric",
        [](const ArmModel& arm, const py::dict& settings, const std::string& out_dir) {
          IsometricSettings st;
          isometricTable().read(toJson(settings, "isometric"), st, "isometric");
          IsometricStudy study;
          {
            CppCall cpp;
            study = runIsometricStudy(arm, st, out_dir);
          }
          py::list runs;
          for (const auto& [type, r] : study.runs) {
            py::dict d;
            d["muscle_model"] = muscleTypeNames().name(type);
            d["t"] = r.reaction_torque_N_m.t;
            d["reaction_torque_N_m"] = r.reaction_torque_N_m.value;
            d["plateau_N_m"] = r.calm.plateau;
            d["overshoot_N_m"] = r.calm.overshoot;
            d["ripple_N_m"] = r.calm.ripple_peak_to_peak;
            d["ringing_N_m"] = r.calm.ringing_peak_to_peak;
            d["dominant_frequency_Hz"] = r.calm.dominant_frequency_Hz;
            runs.append(d);
          }
          return py::make_tuple(runs, study.lock_frequency_Hz, study.markdown);
        });

  m.def("reflex",
        [](const ArmModel& arm, const py::dict& settings, const std::string& out_dir) {
          ReflexSettings st;
          reflexTable().read(toJson(settings, "reflex"), st, "reflex");
          ReflexStudy study;
          {
            CppCall cpp;
            study = runReflexStudy(arm, st, out_dir);
          }
          py::list runs;
          for (const ReflexRun& r : study.runs) {
            py::dict d;
            d["run"] = reflexRunName(r.omega);
            d["omega"] = r.omega;
            d["t"] = r.angle_deg.t;
            d["angle_deg"] = r.angle_deg.value;
            d["first_fire_s"] = r.first_fire_s;
            d["fall_deg"] = r.fall_deg;
            d["fall_time_s"] = r.fall_time_s;
            d["largest_drop_deg"] = r.largest_drop_deg;
            runs.append(d);
          }
          return py::make_tuple(runs, study.markdown);
        });

  m.def("mse", [](const std::vector<double>& t, const std::vector<double>& angle,
                  const std::vector<double>& t_ref, const std::vector<double>& ref,
                  double from_s, double to_s, double dt_s) {
    window("mse", from_s, to_s);
    if (!(dt_s > 0 && (to_s - from_s) / dt_s < 1e8))
      throw outOfRange("mse", "dt_s", dt_s, "(0, inf) s, at most 1e8 points");
    return meanSquaredError(signal("mse", "angle", t, angle),
                            signal("mse", "reference", t_ref, ref), from_s, to_s, dt_s);
  });
  m.def("peak_velocity",
        [](const std::vector<double>& t, const std::vector<double>& omega, double from_s,
           double to_s) {
          window("peak_velocity", from_s, to_s);
          return peakAbs(signal("peak_velocity", "omega", t, omega), from_s, to_s);
        });
  m.def("settling_time",
        [](const std::vector<double>& t, const std::vector<double>& angle, double target,
           double band, double from_s, double to_s) {
          window("settling_time", from_s, to_s);
          if (!(std::isfinite(target) && band > 0 && std::isfinite(band)))
            throw InputError("settling_time: target and band must be finite, band > 0");
          return settlingTime(signal("settling_time", "angle", t, angle), target, band,
                              from_s, to_s);
        });
  m.def("formats", &allFormatsMarkdown, "Every input format's field table, as Markdown.");
  m.def(
      "muscle_columns",
      [](bool study) {
        std::vector<std::string> names;
        for (const MuscleColumn& c : study ? studyMuscleColumns() : muscleColumns())
          names.emplace_back(c.name);
        return names;
      },
      py::arg("study") = false,
      "The per-muscle columns of an arm run (or of the Kistemaker study's series), in "
      "order.");
  m.def(
      "field_names",
      [](const std::string& table) {
        const auto names = [](const auto& t) {
          std::vector<std::string> out;
          for (const auto& f : t.fields()) out.push_back(f.name);
          return out;
        };
        if (table == "muscle") return names(muscleTable());
        if (table == "controller") return names(controllerTable());
        if (table == "row") return names(kistemakerRowTable());
        if (table == "integrator") return names(integratorTable());
        if (table.rfind("activation:", 0) == 0)
          return names(activationTable(activationModelNames().parse(
              table.substr(11), "field_names", "activation model")));
        throw InputError("field_names: no table '" + table +
                         "' (muscle, controller, row, integrator, activation:<model>)");
      },
      "The fields of one of the C++ format tables, in order.");
}
