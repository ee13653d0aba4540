#include "experiment/reach_protocol.h"

#include <nlohmann/json.hpp>

#include "common/field_table.h"
#include "common/input_error.h"
#include "common/units.h"

namespace ehtm {

ReachProtocol::ReachProtocol() {
  optimisation.gravity = true;
  ControllerRow intermittent(ControllerType::kLambda);
  intermittent.command = CommandForm::kIntermittent;
  controllers = {ControllerType::kAlpha, ControllerType::kLambda,
                 ControllerType::kHybridKistemaker, ControllerType::kHybridStandard,
                 intermittent};
}

namespace {

FieldTable<ReachProtocol>::Field posturesField() {
  auto f = FieldTable<ReachProtocol>::describe(
      "postures", "array of objects of numbers", "deg or m",
      "at least two; each names every free coordinate of the model", "required",
      "the start, then the posture each switch moves to: {coordinate: value}, "
      "degrees for a rotation, metres for a translation");
  f.required = true;
  f.read = [](const nlohmann::json& v, ReachProtocol& p, const std::string& ctx) {
    p.postures = postureListFromJson(v, ctx + ": field 'postures'", 2);
  };
  f.write = [](const ReachProtocol& p, nlohmann::json& j) { j["postures"] = p.postures; };
  return f;
}

FieldTable<ReachProtocol>::Field rowsField() {
  auto f = FieldTable<ReachProtocol>::describe(
      "controllers", "array of strings or objects", "-",
      "alpha, lambda, hybrid_kistemaker, hybrid_standard, or a controller row (the "
      "Kistemaker protocol's; kp_by_group and kd_s_by_group name muscles); names unique",
      "the four types and intermittent_lambda",
      "the rows simulated, in the table's order");
  f.read = [](const nlohmann::json& v, ReachProtocol& p, const std::string& ctx) {
    p.controllers = readControllerRows(v, ctx);
  };
  f.write = [](const ReachProtocol& p, nlohmann::json& j) {
    j["controllers"] = controllerRowsJson(p.controllers);
  };
  return f;
}

}  // namespace

const FieldTable<ReachProtocol>& reachProtocolTable() {
  using P = ReachProtocol;
  static const FieldTable<P> table = [] {
    FieldTable<P> t("Reach protocol",
                    "The protocol of `ehtm reach` (experiments/arm26/reach.json): "
                    "movements of a read model between postures under the muscles' "
                    "own controllers.");
    t.note("description", "string", "free text");
    t.custom(posturesField());
    t.numbers("switch_times_s", &P::switch_times_s, "s", Range::nonNegative(),
              "when the controllers switch to the next posture, increasing, one per "
              "target posture");
    t.number("end_time_s", &P::end_time_s, "s", Range::from(0.01, 600), "end of the run")
        .number("dt_out_s", &P::dt_out_s, "s", Range::from(1e-5, 1), "output interval")
        .number("kp", &P::kp, "-", Range::any(), "position gain of Eq. 4")
        .number("kd_s", &P::kd_s, "s", Range::any(), "speed gain of Eq. 4")
        .number("delay_s", &P::delay_s, "s", Range::from(0, 1),
                "neural delay of the length feedback (0, or at least 1 ms)")
        .number("movement_duration_s", &P::movement_duration_s, "s",
                Range::from(0.01, 60), "duration of each minimum-jerk reference step")
        .number("lambda_shift_duration_s", &P::lambda_shift_duration_s, "s",
                Range::nonNegative(), "the lambda targets' linear shift after a switch")
        .number("settling_band_deg", &P::settling_band_deg, "deg or m", Range::positive(),
                "settled: every free coordinate this close to its target")
        .number("score_dt_s", &P::score_dt_s, "s", Range::from(1e-5, 1),
                "grid of the mean squared errors")
        .object("optimisation", &P::optimisation, searchTable(),
                "how the postures' equilibria are found (gravity on by default)")
        .object("integrator", &P::integrator, integratorTable(), "the runs' integrator");
    t.custom(rowsField());
    return t;
  }();
  return table;
}

std::string reachProtocolFormatMarkdown() {
  return reachProtocolTable().markdown();
}

double reachStepDuration(const ReachProtocol& p, std::size_t k) {
  const double next =
      k + 1 < p.switch_times_s.size() ? p.switch_times_s[k + 1] : p.end_time_s;
  return next - p.switch_times_s[k];
}

ReachProtocol reachProtocolFromJson(const nlohmann::json& j, const std::string& ctx) {
  ReachProtocol p = reachProtocolTable().read(j, ctx);
  if (p.switch_times_s.size() + 1 != p.postures.size())
    throw InputError(ctx + ": field 'switch_times_s' has " +
                     std::to_string(p.switch_times_s.size()) + " times for " +
                     std::to_string(p.postures.size()) +
                     " postures (one per posture after the first)");
  for (std::size_t k = 0; k < p.switch_times_s.size(); ++k) {
    const double next =
        k + 1 < p.switch_times_s.size() ? p.switch_times_s[k + 1] : p.end_time_s;
    if (!(p.switch_times_s[k] < next))
      throw outOfRange(
          ctx, "switch_times_s[" + std::to_string(k) + "]", p.switch_times_s[k],
          "[0, " + formatNumber(next) + ") s: increasing, and before end_time_s");
    if (!(p.movement_duration_s <= next - p.switch_times_s[k]))
      throw outOfRange(ctx, "movement_duration_s", p.movement_duration_s,
                       "(0, " + formatNumber(next - p.switch_times_s[k]) +
                           "] s: each step ends before the next switch or the end");
  }
  if (!(p.dt_out_s <= p.end_time_s))
    throw outOfRange(ctx, "dt_out_s", p.dt_out_s, "(0, end_time_s] s");
  if (!(p.score_dt_s <= p.end_time_s))
    throw outOfRange(ctx, "score_dt_s", p.score_dt_s, "(0, end_time_s] s");
  checkDelay(ctx, "delay_s", p.delay_s);
  validate(p.integrator, ctx + ": integrator");
  double shortest = p.end_time_s;
  for (std::size_t k = 0; k < p.switch_times_s.size(); ++k)
    shortest = std::min(shortest, reachStepDuration(p, k));
  for (const ControllerRow& row : p.controllers)
    validateRowTiming(row, p.lambda_shift_duration_s, shortest, ctx);
  return p;
}

ReachProtocol readReachProtocol(const std::string& path) {
  return reachProtocolFromJson(readJsonFile(path), path);
}

MinimumJerkTrajectory reachReference(const ReachProtocol& p, const std::string& name) {
  std::vector<MinimumJerkStep> steps;
  for (std::size_t k = 0; k + 1 < p.postures.size(); ++k)
    steps.push_back({p.switch_times_s[k], p.movement_duration_s, p.postures[k].at(name),
                     p.postures[k + 1].at(name)});
  return MinimumJerkTrajectory(p.postures.front().at(name), steps);
}

}  // namespace ehtm
