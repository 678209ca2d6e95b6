// SPDX-License-Identifier: MIT
// Golden EXPLAIN tests: each golden/NAME.rq is planned over golden/data.trig and its physical
// plan compared with golden/NAME.plan (RKG_UPDATE_GOLDEN=1 rewrites the files).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/unit/query/eval/eval_fixture.h"

namespace rkg::query::testing {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class ExplainGolden : public EngineFixture {};

TEST_F(ExplainGolden, PlansMatchGoldenFiles) {
  const fs::path dir = RKG_OPT_GOLDEN_DIR;
  load(slurp(dir / "data.trig"));
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".rq") continue;
    std::string plan = explain(slurp(entry.path()));
    plan = plan.substr(plan.find("plan:\n"));
    fs::path golden = entry.path();
    golden.replace_extension(".plan");
    if (std::getenv("RKG_UPDATE_GOLDEN")) std::ofstream(golden) << plan;
    EXPECT_EQ(slurp(golden), plan) << entry.path();
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

}  // namespace
}  // namespace rkg::query::testing
