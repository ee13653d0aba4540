#include "experiment/kistemaker_protocol.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "common/field_table.h"
#include "common/format_cell.h"
#include "common/input_error.h"
#include "common/input_file.h"
#include "common/output_file.h"
#include "common/simulation_error.h"
#include "common/units.h"
#include "control/muscle_columns.h"
#include "muscle/activation_dynamics.h"

namespace ehtm {

const EnumNames<CommandForm>& commandFormNames() {
  static const EnumNames<CommandForm> names{{"shift", CommandForm::kShift},
                                            {"intermittent", CommandForm::kIntermittent}};
  return names;
}

std::string ControllerRow::label() const {
  if (!name.empty()) return name;
  return (command == CommandForm::kIntermittent ? "intermittent_" : "") +
         std::string(controllerTypeName(type));
}

namespace {
bool same(double a, double b) {
  return a == b || (std::isnan(a) && std::isnan(b));
}
}  // namespace

bool operator==(const ControllerRow& a, const ControllerRow& b) {
  return a.name == b.name && a.type == b.type && a.command == b.command &&
         same(a.kp, b.kp) && same(a.kd_s, b.kd_s) &&
         same(a.lambda_shift_duration_s, b.lambda_shift_duration_s) &&
         a.kp_by_group == b.kp_by_group && a.kd_s_by_group == b.kd_s_by_group &&
         a.intermittent.levels == b.intermittent.levels &&
         a.intermittent.hold_s == b.intermittent.hold_s;
}

namespace {
double groupValue(const std::map<std::string, double>& by_group, const std::string& group,
                  double row_value, double protocol_value) {
  const auto it = by_group.find(group);
  if (it != by_group.end()) return it->second;
  const auto every = by_group.find(kEveryMuscle);  // "*": every muscle's
  if (every != by_group.end()) return every->second;
  return std::isnan(row_value) ? protocol_value : row_value;
}
}  // namespace

const ControllerRow* findRow(const KistemakerProtocol& p, const std::string& label) {
  for (const ControllerRow& r : p.controllers)
    if (r.label() == label) return &r;
  return nullptr;
}

double rowKp(const ControllerRow& row, const KistemakerProtocol& p,
             const std::string& group) {
  return groupValue(row.kp_by_group, group, row.kp, p.kp);
}

double rowKd(const ControllerRow& row, const KistemakerProtocol& p,
             const std::string& group) {
  return groupValue(row.kd_s_by_group, group, row.kd_s, p.kd_s);
}

double rowShift(const ControllerRow& row, const KistemakerProtocol& p) {
  return std::isnan(row.lambda_shift_duration_s) ? p.lambda_shift_duration_s
                                                 : row.lambda_shift_duration_s;
}

std::vector<double> KistemakerProtocol::equilibriumAngles() const {
  std::vector<double> a{start_angle_deg};
  a.insert(a.end(), target_angles_deg.begin(), target_angles_deg.end());
  return a;
}

namespace {

const FieldTable<KistemakerArm>& armTable() {
  static const FieldTable<KistemakerArm> table = [] {
    FieldTable<KistemakerArm> t(
        "Kistemaker protocol: arm",
        "`source_arm` (optimised) and `target_arm` (transferred to).");
    t.fileName("label", &KistemakerArm::label, "the arm's name in file names and tables")
        .required();
    t.numberMap("paper_mse_deg2", &KistemakerArm::paper_mse_deg2, "deg^2",
                Range::nonNegative(),
                "the paper's published MSE per controller name (section 3.2)");
    return t;
  }();
  return table;
}

const FieldTable<IntermittentCommand>& intermittentTable() {
  using I = IntermittentCommand;
  static const FieldTable<I> table = [] {
    FieldTable<I> t(
        "Kistemaker protocol: intermittent command",
        "A row's `intermittent` pieces (experiment/kistemaker_study.h): piece "
        "j holds E_- + g_j (E_+ - E_-) for hold_j after each switch, then "
        "the command stays at the step's equilibrium E_+.");
    t.numbers("levels", &I::levels, "-", Range::from(-5, 5),
              "g_j of each piece: 1 the target, > 1 beyond it (a burst), < 0 back "
              "past the start (a brake)")
        .numbers("hold_s", &I::hold_s, "s", Range::positive(),
                 "how long each piece is held; as many as levels, their sum less than "
                 "the time to the next switch");
    return t;
  }();
  return table;
}

const FieldTable<ControllerRow>& rowTable() {
  using R = ControllerRow;
  static const FieldTable<R> table = [] {
    FieldTable<R> t("Kistemaker protocol: controller row",
                    "An object entry of `controllers` (a name alone is the paper's row "
                    "of that type: the shift command with the protocol's gains).");
    t.string("name", &R::name,
             "the row's name in tables and file names (letters, digits, _ and -); "
             "default the type's name, intermittent_<type> for that command")
        .choice("type", &R::type, controllerTypeNames(),
                "alpha, lambda, hybrid_kistemaker or hybrid_standard")
        .required()
        .choice("command", &R::command, commandFormNames(),
                "shift (the paper's) or intermittent (pieces, see intermittent)")
        .number("kp", &R::kp, "-", Range::any(), "position gain of Eq. 4")
        .defaultText("the protocol's")
        .number("kd_s", &R::kd_s, "s", Range::any(), "speed gain of Eq. 4")
        .defaultText("the protocol's")
        .number("lambda_shift_duration_s", &R::lambda_shift_duration_s, "s",
                Range::nonNegative(), "the shift command's duration")
        .defaultText("the protocol's")
        .numberMap("kp_by_group", &R::kp_by_group, "-", Range::any(),
                   "kp per muscle group of the arms (a group left out: kp)")
        .numberMap("kd_s_by_group", &R::kd_s_by_group, "s", Range::any(),
                   "kd_s per muscle group of the arms (a group left out: kd_s)")
        .object("intermittent", &R::intermittent, intermittentTable(),
                "the intermittent command's pieces");
    return t;
  }();
  return table;
}

FieldTable<KistemakerProtocol>::Field controllerListField() {
  auto f = FieldTable<KistemakerProtocol>::describe(
      "controllers", "array of strings or objects", "-",
      "alpha, lambda, hybrid_kistemaker, hybrid_standard, or a controller row; names "
      "unique",
      "the four types", "the rows simulated on each arm, in the table's order");
  f.read = [](const nlohmann::json& v, KistemakerProtocol& p, const std::string& ctx) {
    p.controllers = readControllerRows(v, ctx);
  };
  f.write = [](const KistemakerProtocol& p, nlohmann::json& j) {
    j["controllers"] = controllerRowsJson(p.controllers);
  };
  return f;
}

}  // namespace

std::vector<ControllerRow> readControllerRows(const nlohmann::json& v,
                                              const std::string& ctx) {
  if (!v.is_array() || v.empty())
    throw wrongType(ctx, "controllers", "a non-empty array of controllers", v);
  std::vector<ControllerRow> rows;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string rctx = ctx + ": controllers[" + std::to_string(i) + "]";
    ControllerRow row;
    if (v[i].is_string()) {
      row.type = controllerTypeNames().parse(v[i].get<std::string>(), ctx, "controllers");
    } else if (v[i].is_object()) {
      row = rowTable().read(v[i], rctx);
    } else {
      throw wrongType(ctx, "controllers", "controller names or objects", v[i]);
    }
    if (row.type == ControllerType::kReflex) {
      throw InputError(rctx +
                       ": field 'type' = \"reflex\": the study's rows are alpha, "
                       "lambda, hybrid_kistemaker or hybrid_standard");
    }
    for (const ControllerRow& other : rows) {
      if (other.label() == row.label()) {
        throw InputError(rctx + ": a second row named '" + row.label() +
                         "' (give it a 'name')");
      }
    }
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json controllerRowsJson(const std::vector<ControllerRow>& rows) {
  nlohmann::json out = nlohmann::json::array();
  for (const ControllerRow& c : rows) {
    if (c == ControllerRow(c.type)) {
      out.push_back(controllerTypeName(c.type));
      continue;
    }
    // Only what differs from the type's paper row (and the type itself).
    nlohmann::json row = rowTable().write(c);
    const nlohmann::json paper = rowTable().write(ControllerRow(c.type));
    for (auto it = row.begin(); it != row.end();) {
      const bool unset = it->is_number_float() && !std::isfinite(it->get<double>());
      const bool same =
          it.key() != "type" && paper.contains(it.key()) && paper[it.key()] == *it;
      const bool unused = c.command == CommandForm::kShift && it.key() == "intermittent";
      it = unset || same || unused ? row.erase(it) : std::next(it);
    }
    out.push_back(row);
  }
  return out;
}

namespace {

const FieldTable<KistemakerProtocol>& protocolTable() {
  using P = KistemakerProtocol;
  static const FieldTable<P> table = [] {
    FieldTable<P> t(
        "Kistemaker protocol",
        "The study of `ehtm kistemaker` (experiments/kistemaker2006/protocol.json).");
    t.note("description", "string", "free text");
    t.note("movement_duration_source", "string", "where movement_duration_s comes from");
    t.note("lambda_shift_source", "string", "where lambda_shift_duration_s comes from");
    t.note("paper_mse_source", "string", "where the paper's MSEs come from");
    t.note("controllers_source", "string",
           "where the rows and their tuned values come from");
    t.number("start_angle_deg", &P::start_angle_deg, "deg", Range::from(-180, 180),
             "the first equilibrium, where the arm rests at t = 0")
        .required();
    t.numbers("target_angles_deg", &P::target_angles_deg, "deg", Range::from(-180, 180),
              "the next equilibria, one per switch")
        .required();
    t.numbers("switch_times_s", &P::switch_times_s, "s", Range::nonNegative(),
              "when the controllers switch to each target; increasing, before end_time_s")
        .required();
    t.number("end_time_s", &P::end_time_s, "s", Range::from(0, 100, true),
             "end of each run")
        .required();
    t.number("dt_out_s", &P::dt_out_s, "s", Range::from(1e-5, 1),
             "output interval of the time series")
        .number("kp", &P::kp, "-", Range::any(), "position gain of Eq. 4")
        .number("kd_s", &P::kd_s, "s", Range::any(), "speed gain of Eq. 4")
        .number("delay_s", &P::delay_s, "s", Range::nonNegative(),
                "neural delay of the length feedback: 0 or at least 0.001")
        .number("movement_duration_s", &P::movement_duration_s, "s", Range::positive(),
                "duration of each minimum-jerk reference step")
        .number("lambda_shift_duration_s", &P::lambda_shift_duration_s, "s",
                Range::nonNegative(),
                "the lambda targets move linearly over this time from each switch; 0: "
                "they switch")
        .number("settling_band_deg", &P::settling_band_deg, "deg", Range::positive(),
                "settling: within this band of the target until the next switch")
        .number("score_dt_s", &P::score_dt_s, "s", Range::from(1e-5, 1),
                "grid of the MSE")
        .object("optimisation", &P::optimisation, searchTable(),
                "how the source arm's equilibria are found")
        .integer("transfer_iterations", &P::transfer_iterations, Range::from(1, 100),
                 "hybrid iterations of the transfer to the target arm (section 4.4)")
        .object("integrator", &P::integrator, integratorTable(),
                "the integrator of every run")
        .object("source_arm", &P::source_arm, armTable(), "the optimised arm")
        .required()
        .object("target_arm", &P::target_arm, armTable(), "the arm transferred to")
        .required()
        .object("tuning", &P::tuning, tuningTable(), "how `ehtm tune` tunes the rows");
    t.custom(controllerListField());
    return t;
  }();
  return table;
}

}  // namespace

const FieldTable<KistemakerProtocol>& kistemakerProtocolTable() {
  return protocolTable();
}

const FieldTable<ControllerRow>& kistemakerRowTable() {
  return rowTable();
}

std::string kistemakerProtocolFormatMarkdown() {
  return protocolTable().markdown() + "\n" + armTable().markdown() + "\n" +
         rowTable().markdown() + "\n" + intermittentTable().markdown() + "\n" +
         tuningTable().markdown();
}

double stepDuration(const KistemakerProtocol& p, std::size_t k) {
  const double next =
      k + 1 < p.switch_times_s.size() ? p.switch_times_s[k + 1] : p.end_time_s;
  return next - p.switch_times_s[k];
}

void validateRow(const ControllerRow& row, const KistemakerProtocol& p,
                 const ArmModel* model, const std::string& ctx) {
  validateRowTiming(row, p.lambda_shift_duration_s, shortestStep(p), ctx);
  if (model == nullptr) return;
  const std::string rctx = ctx + ": controller row '" + row.label() + "'";
  for (const auto* by_group : {&row.kp_by_group, &row.kd_s_by_group}) {
    for (const auto& item : *by_group) {
      if (model->groupMembers(item.first).empty()) {
        throw InputError(
            rctx + ": field '" +
            (by_group == &row.kp_by_group ? "kp_by_group" : "kd_s_by_group") +
            "' names \"" + item.first + "\", which is not a muscle group of " +
            model->name);
      }
    }
  }
}

void validateRowTiming(const ControllerRow& row, double default_shift_s,
                       double shortest_step_s, const std::string& ctx) {
  const std::string rctx = ctx + ": controller row '" + row.label() + "'";
  if (!isFileNamePart(row.label())) {
    throw InputError(rctx + ": field 'name' must be " + kFileNamePartRule +
                     " (it names the row's files)");
  }
  for (const auto& [field, value] : {std::pair{"kp", row.kp}, {"kd_s", row.kd_s}}) {
    if (std::isinf(value)) throw outOfRange(rctx, field, value, "finite numbers");
  }
  if (row.command == CommandForm::kShift) {
    const double shift = std::isnan(row.lambda_shift_duration_s)
                             ? default_shift_s
                             : row.lambda_shift_duration_s;
    if (!(shift <= shortest_step_s)) {
      throw outOfRange(std::isnan(row.lambda_shift_duration_s) ? ctx : rctx,
                       "lambda_shift_duration_s", shift,
                       "[0, time to the next switch or the end] s");
    }
  } else {
    const IntermittentCommand& c = row.intermittent;
    if (c.levels.empty() || c.levels.size() != c.hold_s.size()) {
      throw InputError(rctx +
                       ": fields 'intermittent.levels' and 'intermittent.hold_s' "
                       "must have the same, non-zero length");
    }
    // Each value's range, as the format declares it (and reading checks it).
    intermittentTable().validate(c, rctx + ": intermittent");
    double total = 0;
    for (double hold : c.hold_s) total += hold;
    if (!(total < shortest_step_s)) {
      throw outOfRange(rctx, "intermittent.hold_s", total,
                       "a sum in (0, " + formatNumber(shortest_step_s) +
                           ") s: less than the time to the next switch or the end");
    }
  }
}

KistemakerProtocol kistemakerProtocolFromJson(const nlohmann::json& j,
                                              const std::string& path) {
  const KistemakerProtocol p = protocolTable().read(j, path);
  if (p.switch_times_s.size() != p.target_angles_deg.size()) {
    throw InputError(
        path +
        ": fields 'switch_times_s' and 'target_angles_deg' must have the same length");
  }
  for (std::size_t k = 0; k < p.switch_times_s.size(); ++k) {
    const bool after =
        k == 0 ? p.switch_times_s[k] >= 0 : p.switch_times_s[k] > p.switch_times_s[k - 1];
    if (!(after && p.switch_times_s[k] < p.end_time_s)) {
      throw outOfRange(path, "switch_times_s", p.switch_times_s[k],
                       "[0, end_time_s) s, strictly increasing");
    }
  }
  checkDelay(path, "delay_s", p.delay_s);
  for (const auto& [field, dt] :
       {std::pair{"dt_out_s", p.dt_out_s}, {"score_dt_s", p.score_dt_s}}) {
    if (!(dt <= p.end_time_s)) throw outOfRange(path, field, dt, "(0, end_time_s] s");
  }
  if (!(p.lambda_shift_duration_s <= shortestStep(p))) {
    throw outOfRange(path, "lambda_shift_duration_s", p.lambda_shift_duration_s,
                     "[0, time to the next switch or the end] s");
  }
  for (const ControllerRow& row : p.controllers) validateRow(row, p, nullptr, path);
  validate(p.integrator, path + ": integrator");
  validate(p.tuning, path + ": tuning");
  for (const KistemakerArm* arm : {&p.source_arm, &p.target_arm}) {
    for (const auto& item : arm->paper_mse_deg2) {
      // A row's name, or a type's (a row the protocol does not simulate).
      const bool known =
          controllerTypeNames().contains(item.first) || findRow(p, item.first) != nullptr;
      if (!known) {
        throw InputError(
            path + ": " + arm->label + ": field 'paper_mse_deg2' names '" + item.first +
            "', which is neither a controller type nor a row of 'controllers'");
      }
    }
  }
  if (p.source_arm.label == p.target_arm.label) {
    throw InputError(path + ": source_arm and target_arm have the same label '" +
                     p.source_arm.label + "' (it names their files)");
  }
  return p;
}

nlohmann::json kistemakerProtocolToJson(const KistemakerProtocol& p) {
  return protocolTable().write(p);
}

KistemakerProtocol readKistemakerProtocol(const std::string& path) {
  return kistemakerProtocolFromJson(readJsonFile(path), path);
}

TransferSettings kistemakerTransferSettings(const KistemakerProtocol& p) {
  TransferSettings t;
  t.iterations = p.transfer_iterations;
  t.kp = p.kp;
  t.kd_s = p.kd_s;
  t.delay_s = p.delay_s;
  t.integrator = p.integrator;
  return t;
}

MinimumJerkTrajectory referenceTrajectory(const KistemakerProtocol& p) {
  std::vector<MinimumJerkStep> steps;
  double from = p.start_angle_deg;
  for (std::size_t k = 0; k < p.target_angles_deg.size(); ++k) {
    steps.push_back(
        {p.switch_times_s[k], p.movement_duration_s, from, p.target_angles_deg[k]});
    from = p.target_angles_deg[k];
  }
  return MinimumJerkTrajectory(p.start_angle_deg, steps);
}

Signal referenceSignal(const KistemakerProtocol& p) {
  const MinimumJerkTrajectory ref = referenceTrajectory(p);
  Signal s;
  const long n = std::lround(p.end_time_s / p.dt_out_s);
  for (long k = 0; k <= n; ++k) {
    s.t.push_back(k * p.dt_out_s);
    s.value.push_back(ref.value(k * p.dt_out_s));
  }
  return s;
}

Signal readReferenceCsv(const std::string& path) {
  std::istringstream in(readInputFile(path));
  std::string line;
  std::getline(in, line);
  Signal s;
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::size_t comma = line.find(',');
    if (comma == std::string::npos || line.find(',', comma + 1) != std::string::npos) {
      throw InputError(path + ": row " + std::to_string(row) +
                       " must be two numbers 't,angle_deg', got: " + line);
    }
    const std::string ctx = path + ": row " + std::to_string(row);
    s.t.push_back(parseFiniteNumber(line.substr(0, comma), ctx + ", column t"));
    s.value.push_back(
        parseFiniteNumber(line.substr(comma + 1), ctx + ", column angle_deg"));
    if (s.t.size() > 1 && !(s.t.back() > s.t[s.t.size() - 2])) {
      throw InputError(ctx + ": times must increase");
    }
  }
  if (s.t.size() < 2) throw InputError(path + ": the reference needs at least two rows");
  return s;
}

void writeReferenceCsv(const Signal& reference, const std::string& path) {
  CsvFile out(path, {"t", "angle_deg"});
  for (std::size_t i = 0; i < reference.t.size(); ++i)
    out.row({reference.t[i], reference.value[i]});
  out.commit();
}

double shortestStep(const KistemakerProtocol& p) {
  double shortest = INFINITY;
  for (std::size_t k = 0; k < p.switch_times_s.size(); ++k)
    shortest = std::min(shortest, stepDuration(p, k));
  return shortest;
}

}  // namespace ehtm
