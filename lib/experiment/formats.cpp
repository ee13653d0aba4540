#include "experiment/formats.h"

#include "arm/arm_model.h"
#include "arm/arm_protocol.h"
#include "control/controller.h"
#include "control/muscle_columns.h"
#include "experiment/isometric_study.h"
#include "experiment/kistemaker_study.h"
#include "experiment/reach_protocol.h"
#include "experiment/reflex_study.h"
#include "lsdyna/umat41_card.h"
#include "multibody/model_protocol.h"
#include "muscle/muscle_file.h"
#include "optimise/eps_file.h"
#include "optimise/equilibrium_search.h"
#include "optimise/transfer.h"
#include "sim/integrator_settings.h"
#include "sim/single_muscle.h"

namespace ehtm {

std::string allFormatsMarkdown() {
  std::string md =
      "Every file is JSON in SI units (degrees only where a name ends in `_deg`). A "
      "field "
      "the format does not know, a missing required field, a value of the wrong type, "
      "a NaN or infinite number, or a value outside its range is an error that names "
      "the file, the field, the value and the allowed range (exit 2). A schedule is a "
      "number (constant), a string `\"t:v,t:v,...\"` [s:unit] or an array of pairs "
      "`[[t, v], ...]`: piecewise linear, two points at one time make a step. From "
      "Python, a dict is read through the same tables.\n\n";
  for (const std::string& part :
       {muscleFormatMarkdown(), armModelFormatMarkdown(), armProtocolFormatMarkdown(),
        modelProtocolFormatMarkdown(), controllerTable().markdown(),
        integratorTable().markdown(), kistemakerProtocolFormatMarkdown(),
        reachProtocolFormatMarkdown(), searchTable().markdown(), epsFormatMarkdown(),
        transferTable().markdown(), singleMuscleTable().markdown(),
        isometricTable().markdown(), reflexTable().markdown()}) {
    md += part + "\n";
  }
  md += muscleColumnsMarkdown() + "\n";
  md +=
      "## umat41 material constants (LS-DYNA)\n\n"
      "What `ehtm export lsdyna` writes into and `ehtm import lsdyna` reads from each "
      "umat41 v2.0 card's constants cm(1..40), in the deck's units (`--units`); "
      "`ehtm` names the muscle or activation field it maps to.\n\n" +
      lsdyna::umat41LayoutMarkdown() + "\n";
  return md;
}

}  // namespace ehtm
