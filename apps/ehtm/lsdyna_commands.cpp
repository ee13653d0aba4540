// `ehtm export lsdyna` and `ehtm import lsdyna`: umat41 material cards for
// LS-DYNA out of an arm's row, and ehtm muscle files out of a deck's cards
// (lsdyna/export_arm.h, lsdyna/import_deck.h).

#include <cstdio>
#include <memory>
#include <string>

#include "ehtm/commands.h"
#include "ehtm/options.h"
#include "lsdyna/export_arm.h"
#include "lsdyna/import_deck.h"

namespace ehtm::cli {

namespace {

struct ExportOptions {
  std::string model, eps, out, ids, units{"kg-m-s"};
  std::string protocol{"experiments/kistemaker2006/protocol.json"};
  std::string row{"hybrid_kistemaker"};
  lsdyna::LsDynaExportOptions deck;
};

struct ImportOptions {
  std::string deck, out, units{"kg-m-s"};
};

const ControllerRow& rowOf(const KistemakerProtocol& p, const std::string& name,
                           const std::string& path) {
  if (const ControllerRow* row = findRow(p, name)) return *row;
  std::string names;
  for (const ControllerRow& r : p.controllers)
    names += (names.empty() ? "" : ", ") + r.label();
  throw InputError("--row: '" + name + "' is not a row of " + path +
                   " (its rows: " + names + ")");
}

std::string unitsHelp() {
  std::string s = "the deck's consistent units: ";
  for (const auto& [name, u] : lsdyna::unitSystemNames().items())
    s += std::string(name) + " (" + lsdyna::unitSystemDescription(u) + "); ";
  return s;
}

}  // namespace

void addLsDynaCommands(CLI::App& app) {
  CLI::App* exp =
      commandGroup(app, "export", "Write a model or a row for another program");
  auto e = std::make_shared<ExportOptions>();
  CLI::App* ex = exp->add_subcommand(
      "lsdyna",
      "umat41 v2.0 material cards (LS-DYNA) of an arm's muscles under one row of the "
      "Kistemaker study: parameters.k (gains, delay), mat.k (MT 41, one card per "
      "muscle), "
      "curves.k (STIM and lambda schedules between the equilibria), ehtm_umat41.k "
      "(includes them) and ids.json into --out. umat41 gates the length feedback "
      "(l_CE(t - delay) > lambda) and starts its delay line at zero.");
  ex->add_option("--model", e->model, "arm model (JSON)")
      ->required()
      ->check(CLI::ExistingFile);
  ex->add_option("--eps", e->eps,
                 "the model's equilibrium file (ehtm optimise, kistemaker)")
      ->required()
      ->check(CLI::ExistingFile);
  ex->add_option("--protocol", e->protocol, "Kistemaker protocol with the row")
      ->capture_default_str();
  ex->add_option("--row", e->row,
                 "the row to export (alpha, lambda, hybrid_kistemaker, a "
                 "tuned or intermittent row)")
      ->capture_default_str();
  ex->add_option("--units", e->units, unitsHelp())->capture_default_str();
  ex->add_option("--first-mid", e->deck.first_mid,
                 "material id of the first muscle (+1 each)")
      ->check(CLI::Range(1L, 99999999L))
      ->capture_default_str();
  ex->add_option("--first-curve", e->deck.first_curve,
                 "curve id of the first muscle's STIM (its lambda +1, +2 each muscle)")
      ->check(CLI::Range(1L, 99999999L))
      ->capture_default_str();
  ex->add_option("--ids", e->ids,
                 "ids by muscle (an ids.json as this command writes it), "
                 "instead of --first-mid and --first-curve")
      ->check(CLI::ExistingFile);
  ex->add_option("--settle", e->deck.settle_s,
                 "hold the start equilibrium this long before the protocol's t = 0 [s] "
                 "(umat41 starts at q0)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  ex->add_option("--musout-dt", e->deck.musout_dt_s,
                 "umat41's musout interval cm(30) [s]")
      ->check(CLI::Range(1e-9, 1000.0))
      ->capture_default_str();
  ex->add_option("--out", e->out, "output folder")->required();
  ex->callback([e] {
    e->deck.units = lsdyna::unitSystemNames().parse(e->units, "--units", "units");
    const ArmModel model = readArmModel(e->model);
    const KistemakerProtocol p = readKistemakerProtocol(e->protocol);
    const ControllerRow& row = rowOf(p, e->row, e->protocol);
    if (!e->ids.empty()) e->deck.ids = lsdyna::readMuscleIds(e->ids);
    e->deck.source = e->model + ", " + e->eps + ", " + e->protocol;
    const auto paths =
        lsdyna::exportArmDeck(model, readEpsFile(e->eps, model), row, p, e->deck, e->out);
    std::printf("%s: row %s as %zu umat41 cards, units %s\n", model.name.c_str(),
                row.label().c_str(), model.muscles.size(), e->units.c_str());
    for (const std::string& path : paths) std::printf("wrote %s\n", path.c_str());
  });

  CLI::App* imp =
      commandGroup(app, "import", "Read a model or materials of another program");
  auto i = std::make_shared<ImportOptions>();
  CLI::App* im = imp->add_subcommand(
      "lsdyna",
      "The umat41 (MT 41) materials of an LS-DYNA deck and its *INCLUDEs, *PARAMETERs "
      "resolved: for each a muscle file <name>.json (ehtm muscle --params) and its "
      "controller <name>_controller.json (ehtm muscle --controller), in --out.");
  im->add_option("deck", i->deck, "the deck's main keyword file")
      ->required()
      ->check(CLI::ExistingFile);
  im->add_option("--units", i->units, unitsHelp())->capture_default_str();
  im->add_option("--out", i->out, "output folder")->required();
  im->callback([i] {
    const auto units = lsdyna::unitSystemNames().parse(i->units, "--units", "units");
    for (const lsdyna::ImportedMuscle& m :
         lsdyna::importUmat41Deck(i->deck, units, i->out)) {
      const lsdyna::Umat41Material& mat = m.material;
      std::printf("mid %ld %-12s F_max %8.2f N, l_CEopt %.5f m, l_SEE0 %.5f m, %s, %s\n",
                  mat.mid, mat.name.c_str(), mat.params.F_max, mat.params.l_CEopt,
                  mat.params.l_SEE0, activationModelName(mat.params.activation.model),
                  controllerTypeName(mat.controller.type));
      std::printf("  wrote %s%s%s\n", m.muscle_file.c_str(),
                  m.controller_file.empty() ? "" : ", ", m.controller_file.c_str());
    }
  });
}

}  // namespace ehtm::cli
