// The formats' documentation comes from their tables and stands in docs/formats.md.

#include "experiment/formats.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "arm_fixtures.h"
#include "common/field_table.h"
#include "experiment/kistemaker_study.h"
#include "test_support.h"

namespace ehtm {
namespace {

TEST(Formats, DocsPageIsTheOutputOfEhtmFormats) {
  std::ifstream in(test::sourcePath("docs/formats.md"));
  std::stringstream readme;
  readme << in.rdbuf();
  const std::string text = readme.str();
  const std::string begin = "<!-- ehtm formats: begin -->\n",
                    end = "<!-- ehtm formats: end -->";
  const std::size_t b = text.find(begin), e = text.find(end);
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(e, std::string::npos);
  std::stringstream readme_section(text.substr(b + begin.size(), e - b - begin.size()));
  std::stringstream generated(allFormatsMarkdown());
  std::string a, g;
  int line = 0;
  while (true) {
    const bool more_a = static_cast<bool>(std::getline(readme_section, a));
    const bool more_g = static_cast<bool>(std::getline(generated, g));
    ++line;
    if (!more_a && !more_g) break;
    ASSERT_TRUE(more_a == more_g && a == g)
        << "docs/formats.md differs from `ehtm formats` at its line "
        << line << " (run scripts/update_formats.sh):\n docs: " << a
        << "\n formats: " << g;
  }
}

TEST(Formats, EveryFormatIsDocumentedWithEachOfItsFields) {
  const std::string md = allFormatsMarkdown();
  for (const char* heading :
       {"## Muscle\n", "## Activation: zajac", "## Arm model\n",
        "## Arm model: muscle", "## Protocol\n", "## Protocol: load", "## Controller",
        "## Integrator", "## Kistemaker protocol\n", "## Optimisation",
        "## Equilibrium file\n", "## Single-muscle settings", "## Isometric settings",
        "## Reflex settings"}) {
    EXPECT_NE(md.find(heading), std::string::npos) << heading;
  }
  // Defaults are the structs' own: the table shows what a default struct holds.
  EXPECT_NE(md.find("| `kp` | number | - | 3 |"), std::string::npos);
  EXPECT_NE(md.find("| `kd_s` | number | s | 1 |"), std::string::npos);
  EXPECT_NE(md.find("| `starts` | integer | - | 6 |"), std::string::npos);
  EXPECT_EQ(KistemakerProtocol{}.kp, 3.0);
  EXPECT_EQ(SearchOptions{}.starts, 6);
}

TEST(Formats, AProtocolWrittenByItsTableReadsBackTheSame) {
  const KistemakerProtocol p =
      readKistemakerProtocol(test::dataPath("kistemaker_protocol.json"));
  const nlohmann::json written = kistemakerProtocolToJson(p);
  const KistemakerProtocol back = kistemakerProtocolFromJson(written, "written");
  EXPECT_EQ(kistemakerProtocolToJson(back), written);
  EXPECT_EQ(back.target_angles_deg, p.target_angles_deg);
  EXPECT_EQ(back.optimisation.starts, p.optimisation.starts);
  EXPECT_EQ(back.integrator.accuracy, p.integrator.accuracy);
  EXPECT_EQ(back.source_arm.paper_mse_deg2, p.source_arm.paper_mse_deg2);
  EXPECT_EQ(back.controllers, p.controllers);
}

TEST(Formats, AnArmModelWrittenByItsTableReadsBackTheSame) {
  const ArmModel m = test::twoMuscleArm();
  const nlohmann::json written = armModelTable().write(m);
  const ArmModel back = armModelFromJson(written, "written");
  ASSERT_EQ(back.muscles.size(), 2u);
  ASSERT_TRUE(back.muscles[1].wrap_cylinder.has_value());
  // Directions are normalised when read: equal to rounding.
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(back.muscles[1].wrap_cylinder->axis[i],
                m.muscles[1].wrap_cylinder->axis[i], 1e-15);
  EXPECT_EQ(back.muscles[1].wrap_cylinder->sense, WrapSense::kPositive);
  EXPECT_EQ(back.muscles[1].path.size(), m.muscles[1].path.size());
  EXPECT_EQ(back.muscles[1].path_length_offset_m, m.muscles[1].path_length_offset_m);
  EXPECT_EQ(back.elbow.range_max_rad, m.elbow.range_max_rad);
  EXPECT_EQ(back.muscles[0].params.F_max, m.muscles[0].params.F_max);
}

}  // namespace
}  // namespace ehtm
