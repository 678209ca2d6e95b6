// SPDX-License-Identifier: MIT
// Golden tests: every golden/NAME.rq (query) or NAME.ru (update) translates to the algebra
// printed in golden/NAME.sse.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "query/algebra/algebra.h"
#include "query/parse/parser.h"

namespace fs = std::filesystem;
using namespace rkg::query;

namespace {

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string trimTrailing(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

std::vector<fs::path> goldenInputs() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(RKG_ALGEBRA_GOLDEN_DIR)) {
    auto ext = e.path().extension();
    if (ext == ".rq" || ext == ".ru") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

class Golden : public ::testing::TestWithParam<fs::path> {};

TEST_P(Golden, TranslatesToExpectedAlgebra) {
  const fs::path input = GetParam();
  fs::path expectedFile = input;
  expectedFile.replace_extension(".sse");
  ASSERT_TRUE(fs::exists(expectedFile)) << "missing " << expectedFile;
  std::string text = readFile(input);
  std::string actual;
  if (input.extension() == ".ru") {
    actual = algebra::toSse(algebra::translate(parse::parseUpdate(text)));
  } else {
    actual = algebra::toSse(algebra::translate(parse::parseQuery(text)));
  }
  EXPECT_EQ(trimTrailing(readFile(expectedFile)), trimTrailing(actual)) << "for " << input;
}

INSTANTIATE_TEST_SUITE_P(Files, Golden, ::testing::ValuesIn(goldenInputs()),
                         [](const ::testing::TestParamInfo<fs::path>& info) {
                           std::string n = info.param.stem().string() + "_" +
                                           info.param.extension().string().substr(1);
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(GoldenSet, IsNotEmpty) { EXPECT_GE(goldenInputs().size(), 10u); }

}  // namespace
