// An arm's rows out as umat41 cards and back: every parameter to the printed
// precision; the card's fields in umat41's order (read here by position, as
// umat41 reads them) give ehtm's muscle forces; and umat41 v2.0's public
// example deck, where it is at hand.

#include "lsdyna/export_arm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include "lsdyna/import_deck.h"
#include "lsdyna/keyword_field.h"
#include "muscle/muscle_file.h"
#include "sim/single_muscle.h"
#include "test_support.h"

namespace ehtm::lsdyna {
namespace {

namespace fs = std::filesystem;

// Equilibria at the protocol's angles: input data for the export (values in
// the ranges the optimiser gives; their physics is not what is tested here).
EquilibriumSet fixtureEquilibria(const ArmModel& model, const KistemakerProtocol& p) {
  EquilibriumSet eps;
  eps.model = model.name;
  eps.criterion = "stiffness";
  eps.gravity = true;
  int k = 0;
  for (double angle : p.equilibriumAngles()) {
    EquilibriumPoint e;
    e.target_deg = angle;
    for (std::size_t i = 0; i < model.muscles.size(); ++i) {
      const ArmMuscle& m = model.muscles[i];
      e.stimulation[m.id] = 0.02 + 0.013 * static_cast<double>(i) + 0.05 * k;
      e.group_stimulation[m.group] = e.stimulation[m.id];
      e.lambda_m[m.id] =
          m.params.l_CEopt * (0.85 + 0.07 * k + 0.011 * static_cast<double>(i));
    }
    eps.equilibria.push_back(e);
    ++k;
  }
  return eps;
}

const ControllerRow& row(const KistemakerProtocol& p, const std::string& label) {
  for (const ControllerRow& r : p.controllers)
    if (r.label() == label) return r;
  throw std::runtime_error("no row " + label);
}

std::string freshDir(const std::string& name) {
  const std::string dir = test::tempPath(name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// What the writer's field makes of a value (deck units), back in SI.
double printed(double si, UnitSystem u, Dimension d, int width) {
  double v = 0;
  EXPECT_TRUE(parseReal(formatReal(fromSi(u, d, si), width, "test"), &v));
  return toSi(u, d, v);
}

void expectSameSchedule(const PiecewiseLinear& a, const PiecewiseLinear& b,
                        double scale) {
  ASSERT_EQ(a.points().size(), b.points().size());
  for (std::size_t i = 0; i < a.points().size(); ++i) {
    EXPECT_NEAR(a.points()[i].t, b.points()[i].t,
                1e-14 * std::max(1.0, std::fabs(a.points()[i].t)));
    EXPECT_NEAR(a.points()[i].value, b.points()[i].value, 1e-15 * scale);
  }
}

TEST(LsDynaExport, BothArmsEveryUnitSystemAndRowReadBackToThePrintedPrecision) {
  const KistemakerProtocol p =
      readKistemakerProtocol(test::sourcePath(test::kKistemakerProtocol));
  for (const std::string& arm : {test::kFemaleArm, test::kMaleArm}) {
    const ArmModel model = readArmModel(test::sourcePath(arm));
    const EquilibriumSet eps = fixtureEquilibria(model, p);
    for (const auto& [unit, u] : unitSystemNames().items()) {
      for (const std::string label :
           {"alpha", "lambda", "hybrid_kistemaker", "lambda_tuned",
            "hybrid_kistemaker_tuned", "intermittent_hybrid_kistemaker"}) {
        SCOPED_TRACE(model.name + ", " + unit + ", " + label);
        LsDynaExportOptions o;
        o.units = u;
        o.settle_s = 0.5;
        const Umat41Deck deck = armDeck(model, eps, row(p, label), p, o);
        const std::string dir = freshDir("export_" + std::string(unit));
        writeUmat41Files(deck, u, dir);
        const auto back = readUmat41Deck(dir + "/ehtm_umat41.k", u);
        ASSERT_EQ(back.size(), model.muscles.size());
        for (std::size_t i = 0; i < back.size(); ++i) {
          const Umat41Material& w = deck.materials[i];
          const Umat41Material& r = back[i];
          EXPECT_EQ(r.name, model.muscles[i].id);
          EXPECT_EQ(r.mid, 1000 + static_cast<long>(i));
          EXPECT_EQ(r.params.activation.model, w.params.activation.model);
          for (const Umat41Field& f : umat41Layout()) {
            if (f.muscle == nullptr && f.activation == nullptr) continue;
            if (f.activation_option >= 0 && f.activation_option != 2)
              continue;                                              // Hatze arms
            if (f.activation == &ActivationParameters::k) continue;  // simplified: 1e20
            const double wv =
                f.muscle ? w.params.*f.muscle : w.params.activation.*f.activation;
            const double rv =
                f.muscle ? r.params.*f.muscle : r.params.activation.*f.activation;
            EXPECT_NEAR(rv, printed(wv, u, f.dimension, kFieldWidth),
                        1e-15 * std::fabs(wv))
                << f.symbol;
            EXPECT_NEAR(rv, wv, 5e-6 * std::fabs(wv)) << f.symbol;
          }
          // The controller as umat41 runs it, its schedules to 20-character precision.
          EXPECT_EQ(r.controller.type, w.controller.type);
          if (w.controller.type != ControllerType::kLambda)
            expectSameSchedule(r.controller.stim_open, w.controller.stim_open, 1.0);
          if (w.controller.type == ControllerType::kAlpha) continue;
          const std::string group = model.muscles[i].group;
          EXPECT_NEAR(r.controller.kp, rowKp(row(p, label), p, group),
                      5e-6 * r.controller.kp);
          EXPECT_NEAR(r.controller.kd_s, rowKd(row(p, label), p, group),
                      5e-6 * r.controller.kd_s);
          EXPECT_EQ(r.controller.delay_s, p.delay_s);
          EXPECT_TRUE(r.controller.feedback_only_when_stretched);
          EXPECT_EQ(r.controller.history_start, HistoryStart::kZero);
          expectSameSchedule(r.controller.lambda_m, w.controller.lambda_m,
                             w.params.l_CEopt);
        }
        // The start equilibrium is held through the settling time.
        const ArmMuscle& first = model.muscles.front();
        if (label != "lambda" && label != "lambda_tuned") {
          EXPECT_EQ(deck.materials[0].controller.stim_open.value(0.49),
                    eps.equilibria[0].stimulation.at(first.id));
        }
      }
    }
  }
}

// ---- The card read as umat41 reads it ---------------------------------------
// Written from the header of umat41 v2.0's source (dyn21_for_publication.f),
// independently of lsdyna/umat41_card.cpp: cm(i) by its position on the card.

std::string trim(const std::string& s) {
  const std::size_t b = s.find_first_not_of(' ');
  return b == std::string::npos ? "" : s.substr(b, s.find_last_not_of(' ') - b + 1);
}

std::vector<std::string> dataLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '$') lines.push_back(line);
  return lines;
}

struct Umat41Reading {
  std::map<std::string, std::array<double, 41>> cm;  // by title; cm[i] = cm(i)
  std::map<long, std::vector<PiecewiseLinear::Point>> curves;
};

Umat41Reading readAsUmat41(const std::string& dir) {
  std::map<std::string, double> params;
  for (const std::string& l : dataLines(dir + "/parameters.k"))
    if (l[0] == 'R') params[trim(l.substr(1, 9))] = std::stod(l.substr(10, 10));
  auto field = [&](const std::string& line, int k, int width) {
    const std::string t = trim(line.substr(static_cast<std::size_t>(k * width),
                                           static_cast<std::size_t>(width)));
    return t[0] == '&' ? params.at(t.substr(1)) : std::stod(t);
  };
  Umat41Reading r;
  const auto mat = dataLines(dir + "/mat.k");
  for (std::size_t i = 0; i < mat.size(); ++i) {
    if (mat[i] != "*MAT_USER_DEFINED_MATERIAL_MODELS_TITLE") continue;
    std::array<double, 41> cm{};
    for (int c = 1; c <= 40; ++c)
      cm[c] = field(mat[i + 4 + static_cast<std::size_t>((c - 1) / 8)], (c - 1) % 8, 10);
    r.cm[mat[i + 1]] = cm;
  }
  const auto curves = dataLines(dir + "/curves.k");
  for (std::size_t i = 0; i < curves.size(); ++i) {
    if (curves[i] != "*DEFINE_CURVE_TITLE") continue;
    const long id = static_cast<long>(field(curves[i + 2], 0, 10));
    for (std::size_t j = i + 3; j < curves.size() && curves[j][0] != '*'; ++j)
      r.curves[id].push_back({field(curves[j], 0, 20), field(curves[j], 1, 20)});
  }
  return r;
}

TEST(LsDynaExport, TheCardReadInUmat41sOrderGivesEhtmsMuscleForces) {
  // THUMS units, so that every dimensional field is converted on the way.
  KistemakerProtocol p =
      readKistemakerProtocol(test::sourcePath(test::kKistemakerProtocol));
  p.delay_s = 0.025;
  const ArmModel model = readArmModel(test::sourcePath(test::kFemaleArm));
  const EquilibriumSet eps = fixtureEquilibria(model, p);
  const ControllerRow& hybrid = row(p, "hybrid_kistemaker");
  LsDynaExportOptions o;
  o.units = UnitSystem::kMmMsKgKN;
  const std::string dir = test::tempPath("export_umat41_order");
  exportArmDeck(model, eps, hybrid, p, o, dir);
  const Umat41Reading card = readAsUmat41(dir);
  const ArmSetup setup = kistemakerSetup(model, eps, hybrid, p);
  const double mm = 1e-3, ms = 1e-3, kN = 1e3;
  double worst = 0;
  for (std::size_t i = 0; i < model.muscles.size(); ++i) {
    const ArmMuscle& muscle = model.muscles[i];
    const std::array<double, 41>& cm = card.cm.at(muscle.id);
    ASSERT_EQ(cm[1], 2);   // Hatze
    ASSERT_EQ(cm[33], 2);  // hybrid
    MuscleParameters q;
    q.activation.model =
        cm[6] >= 1e17 ? ActivationModel::kHatzeSimplified : ActivationModel::kHatze;
    q.activation.q0 = cm[3];
    q.activation.c = cm[4];
    q.activation.eta = cm[5];
    q.activation.k = cm[6];
    q.activation.m = cm[7] / ms;
    q.F_max = cm[9] * kN;
    q.l_CEopt = cm[10] * mm;
    q.dW_des = cm[11];
    q.nu_CEdes = cm[12];
    q.dW_asc = cm[13];
    q.nu_CEasc = cm[14];
    q.A_rel0 = cm[15];
    q.B_rel0 = cm[16] / ms;
    q.S_ecc = cm[17];
    q.F_ecc = cm[18];
    q.L_PEE0 = cm[19];
    q.nu_PEE = cm[20];
    q.F_PEE = cm[21];
    q.l_SEE0 = cm[22] * mm;
    q.dU_SEEnll = cm[23];
    q.dU_SEEl = cm[24];
    q.dF_SEE0 = cm[25] * kN;
    q.D_SE = cm[27];
    q.R_SE = cm[28];
    ControllerParameters c;  // umat41's hybrid: gated, its ring buffer starting at zero
    c.type = ControllerType::kHybridKistemaker;
    c.feedback_only_when_stretched = true;
    c.history_start = HistoryStart::kZero;
    auto curve = [&](double id, double unit) {
      std::vector<PiecewiseLinear::Point> pts = card.curves.at(static_cast<long>(id));
      for (auto& pt : pts) {
        pt.t *= ms;
        pt.value *= unit;
      }
      return PiecewiseLinear(pts, "curve");
    };
    c.stim_open = curve(cm[2], 1.0);
    c.lambda_m = curve(cm[34], mm);
    c.kp = cm[35];
    c.kd_s = cm[36] * ms;
    c.delay_s = cm[37] * ms;

    SingleMuscleProtocol run;
    const double l0 = muscle.params.l_CEopt + muscle.params.l_SEE0 * 1.03;
    run.l_MTU_m = PiecewiseLinear({{0, l0},
                                   {0.2, l0},
                                   {0.6, l0 + 0.01},
                                   {1.6, l0 + 0.01},
                                   {2.0, l0 - 0.005},
                                   {3.0, l0 - 0.005}},
                                  "l_MTU");
    run.duration_s = p.end_time_s;
    run.dt_out_s = 0.005;
    // Fixed steps, the same for both runs: what differs is the card alone, not
    // the step control's choices at the feedback's kinks.
    run.integrator.fixed_step_s = 1e-3;
    std::vector<double> f_ehtm, f_card;
    run.controller = asUmat41Runs(setup.controllers[i]);
    const SimulationStats ehtm_run = runSingleMuscle(
        muscle.params, run, [&](const SingleMuscleRow& r) { f_ehtm.push_back(r.F_MTU); });
    ASSERT_FALSE(ehtm_run.failed) << ehtm_run.failure;
    run.controller = c;
    const SimulationStats card_run =
        runSingleMuscle(q, run, [&](const SingleMuscleRow& r) { f_card.push_back(r.F_MTU); });
    ASSERT_FALSE(card_run.failed) << card_run.failure;
    ASSERT_EQ(f_ehtm.size(), f_card.size());
    for (std::size_t k = 0; k < f_ehtm.size(); ++k) {
      ASSERT_TRUE(std::isfinite(f_ehtm[k]) && std::isfinite(f_card[k]));
      worst = std::max(worst, std::fabs(f_ehtm[k] - f_card[k]) / muscle.params.F_max);
    }
  }
  RecordProperty("worst_force_difference_per_F_max", std::to_string(worst));
  std::printf("largest force difference, card against ehtm: %.3g F_max\n", worst);
  // The target is 2e-3 F_max against umat41 itself, which agrees with ehtm to
  // 8e-4; the card's own share is its fields' rounding.
  EXPECT_LE(worst, 1e-6);
}

TEST(LsDynaImport, TheExportedFilesRunAsMuscleFiles) {
  const KistemakerProtocol p =
      readKistemakerProtocol(test::sourcePath(test::kKistemakerProtocol));
  const ArmModel model = readArmModel(test::sourcePath(test::kMaleArm));
  const std::string dir = test::tempPath("export_for_import");
  exportArmDeck(model, fixtureEquilibria(model, p), row(p, "lambda"), p, {}, dir);
  const std::string out = freshDir("imported");
  const auto imported = importUmat41Deck(dir + "/ehtm_umat41.k", UnitSystem::kKgMS, out);
  ASSERT_EQ(imported.size(), model.muscles.size());
  for (const ImportedMuscle& m : imported) {
    EXPECT_EQ(fs::path(m.muscle_file).parent_path(), fs::path(out));
    const MuscleParameters back = readMuscleFile(m.muscle_file);
    EXPECT_EQ(back.F_max, m.material.params.F_max);
    std::ifstream in(m.controller_file);
    ASSERT_TRUE(in.good()) << m.controller_file;
  }
}

TEST(LsDynaImport, FileNamesFromCardsStayInsideTheFolder) {
  EXPECT_EQ(fileSafeName("../../etc/passwd"), "etc_passwd");
  EXPECT_EQ(fileSafeName("MEF muscle material"), "MEF_muscle_material");
  EXPECT_EQ(fileSafeName("/"), "");
  EXPECT_EQ(fileSafeName(".hidden"), "hidden");
}

// umat41 v2.0's public arm example (chriskbach/Extended-Hill-type-Muscle-Model-
// for-LS-DYNA, example/simplifiedArmModelEPcontrolv2.0): read through its
// main.k where the deck is at hand (EHTM_UMAT41_EXAMPLE, or shared/data beside
// the checkout); it is not part of this repository.
TEST(LsDynaImport, TheUmat41PublicExampleReadsAsItsMatK) {
  const char* env = std::getenv("EHTM_UMAT41_EXAMPLE");
  const std::string main_k =
      env ? env : test::sourcePath("../shared/data/umat41-v2.0-example/main.k");
  if (!fs::exists(main_k)) GTEST_SKIP() << "umat41's public example is not at " << main_k;
  const auto m = readUmat41Deck(main_k, UnitSystem::kKgMS);
  ASSERT_EQ(m.size(), 5u);
  const std::vector<std::string> names{"MEF muscle material", "MEE muscle material",
                                       "BEF muscle material", "BEE muscle material",
                                       "BB muscle material"};
  const double F_max[] = {420, 1550, 420, 603, 414};
  const double l_CEopt[] = {0.102, 0.102, 0.051, 0.146, 0.168};
  const double l_SEE0[] = {0.1899, 0.2048, 0.0948, 0.2493, 0.2863};
  const double dF_SEE0[] = {568.0, 620.0, 165.60001, 241.2, 241.2};
  // main.k's *PARAMETERs: the stimulations and lambdas at t = 0 and from 1.5 s.
  const double stim1[] = {0.0010, 0.3220, 0.12, 0.1845, 0.1845};
  const double stim2[] = {0.3689, 0.30605, 0.4, 0.29658, 0.4};
  const double lambda1[] = {9.012e-2, 6.000e-2, 6.77e-2, 7.067e-2, 7.608e-2};
  const double lambda2[] = {5.012e-2, 8.654e-2, 5.77e-2, 1.067e-1, 5.608e-2};
  for (std::size_t i = 0; i < 5; ++i) {
    SCOPED_TRACE(names[i]);
    EXPECT_EQ(m[i].mid, 900001 + static_cast<long>(i));
    EXPECT_EQ(m[i].name, names[i]);
    EXPECT_EQ(m[i].params.F_max, F_max[i]);
    EXPECT_EQ(m[i].params.l_CEopt, l_CEopt[i]);
    EXPECT_EQ(m[i].params.l_SEE0, l_SEE0[i]);
    EXPECT_EQ(m[i].params.dF_SEE0, dF_SEE0[i]);
    EXPECT_EQ(m[i].params.dW_des, 0.39);
    EXPECT_EQ(m[i].params.D_SE, 0.30000001);
    EXPECT_EQ(m[i].params.activation.model, ActivationModel::kHatze);
    EXPECT_EQ(m[i].params.activation.k, 2.9000001);
    EXPECT_EQ(m[i].controller.type, ControllerType::kHybridKistemaker);  // &control = 2
    EXPECT_EQ(m[i].controller.kp, 3.0);
    EXPECT_EQ(m[i].controller.kd_s, 1.0);
    EXPECT_EQ(m[i].controller.delay_s, 0.0);
    EXPECT_EQ(m[i].controller.stim_open.value(1.0), stim1[i]);
    EXPECT_EQ(m[i].controller.stim_open.value(2.0), stim2[i]);
    EXPECT_EQ(m[i].controller.lambda_m.value(1.0), lambda1[i]);
    EXPECT_EQ(m[i].controller.lambda_m.value(2.0), lambda2[i]);
  }
}

}  // namespace
}  // namespace ehtm::lsdyna
