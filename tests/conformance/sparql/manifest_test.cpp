// SPDX-License-Identifier: MIT
// Tests of the manifest reader: entries in list order, mf:include (each file once), actions
// resolved against the manifest's location, descriptions outside mf:entries ignored.
#include <gtest/gtest.h>

#include <fstream>

#include "tests/conformance/sparql/manifest.h"

namespace fs = std::filesystem;
using namespace rkg::conformance;

namespace {

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

const char* kPrefixes =
    "@prefix mf: <http://www.w3.org/2001/sw/DataAccess/tests/test-manifest#> .\n"
    "@prefix qt: <http://www.w3.org/2001/sw/DataAccess/tests/test-query#> .\n"
    "@prefix dawgt: <http://www.w3.org/2001/sw/DataAccess/tests/test-dawg#> .\n"
    "@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .\n";

class ManifestTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("rkg_manifest_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    write(dir_ / "manifest-all.ttl", std::string(kPrefixes) +
                                         "<> a mf:Manifest ; mf:include ( <a/manifest.ttl> "
                                         "<b/manifest.ttl> <a/manifest.ttl> ) .\n");
    write(dir_ / "a/manifest.ttl",
          std::string(kPrefixes) +
              "<> a mf:Manifest ; rdfs:label \"A\" ; mf:entries ( <#t2> <#t1> ) .\n"
              "<#t1> a mf:PositiveSyntaxTest11 ; mf:name \"one\" ; mf:action <q1.rq> ;\n"
              "  dawgt:approval dawgt:Approved .\n"
              "<#t2> a mf:QueryEvaluationTest ; mf:name \"two\" ;\n"
              "  mf:action [ qt:query <q2.rq> ; qt:data <d.ttl> ] ; mf:result <r.srx> .\n"
              "<#t3> a mf:NegativeSyntaxTest11 ; mf:name \"not listed\" ; mf:action <q3.rq> .\n");
    write(dir_ / "b/manifest.ttl",
          std::string(kPrefixes) +
              "<> a mf:Manifest ; mf:entries ( <#u1> ) ; mf:include ( <../manifest-all.ttl> ) .\n"
              "<#u1> a mf:NegativeUpdateSyntaxTest11 ; mf:name \"bad\" ; mf:action <u.ru> .\n");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(ManifestTest, FollowsIncludesOnceInOrder) {
  ManifestSet set(dir_ / "manifest-all.ttl");
  const auto& files = set.files();
  ASSERT_EQ(files.size(), 3u);  // the cycle back to manifest-all and the repeat of a/ are cut
  EXPECT_EQ(files[0].path.filename(), "manifest-all.ttl");
  EXPECT_TRUE(files[0].tests.empty());
  EXPECT_EQ(files[1].path.parent_path().filename(), "a");
  EXPECT_EQ(files[1].label, "A");
  EXPECT_EQ(files[2].path.parent_path().filename(), "b");
}

TEST_F(ManifestTest, EntriesInListOrderWithProperties) {
  ManifestSet set(dir_ / "a");  // a folder means its manifest.ttl
  ASSERT_EQ(set.files().size(), 1u);
  const auto& tests = set.files()[0].tests;
  ASSERT_EQ(tests.size(), 2u);  // <#t3> is described but not listed
  EXPECT_EQ(tests[0].name, "two");
  EXPECT_EQ(tests[1].name, "one");
  EXPECT_EQ(tests[1].type, std::string(kMf) + "PositiveSyntaxTest11");
  EXPECT_EQ(tests[1].approval, std::string(kDawgt) + "Approved");
  ASSERT_TRUE(tests[1].action);
  EXPECT_EQ(urlToPath(tests[1].action->value), fs::absolute(dir_ / "a/q1.rq").lexically_normal());
  ASSERT_TRUE(tests[0].action);
  EXPECT_TRUE(tests[0].action->isBlank());
  auto query = tests[0].graph->object(*tests[0].action, std::string(kQt) + "query");
  ASSERT_TRUE(query);
  EXPECT_EQ(urlToPath(query->value).filename(), "q2.rq");
  ASSERT_TRUE(tests[0].result);
  EXPECT_EQ(urlToPath(tests[0].result->value).filename(), "r.srx");
}

TEST_F(ManifestTest, MissingManifestThrows) {
  EXPECT_ANY_THROW(ManifestSet(dir_ / "nope/manifest.ttl"));
}

}  // namespace
