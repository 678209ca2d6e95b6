// SPDX-License-Identifier: MIT
// Dataset isomorphism with blank nodes.
#include "storage/isomorphism.h"

#include <gtest/gtest.h>

#include "test_util.h"

using namespace rkg::storage;
using rkg::storage::testing::parseQuads;

TEST(Isomorphism, RelabelledBlankNodesMatch) {
  auto a = parseQuads("_:a <http://p> _:b . _:b <http://p> _:c . _:c <http://q> \"x\" .");
  auto b = parseQuads("_:z <http://p> _:y . _:y <http://p> _:x . _:x <http://q> \"x\" .");
  EXPECT_TRUE(isomorphic(a, b));
}

TEST(Isomorphism, StructureMatters) {
  auto a = parseQuads("_:a <http://p> _:b . _:b <http://p> _:a .");
  auto b = parseQuads("_:a <http://p> _:a . _:b <http://p> _:b .");
  EXPECT_FALSE(isomorphic(a, b));
}

TEST(Isomorphism, SymmetricCyclesNeedBacktracking) {
  // Two 3-cycles vs one 6-cycle: colour refinement alone cannot tell them apart.
  auto a = parseQuads(
      "_:a <http://p> _:b . _:b <http://p> _:c . _:c <http://p> _:a ."
      "_:d <http://p> _:e . _:e <http://p> _:f . _:f <http://p> _:d .");
  auto b = parseQuads(
      "_:a <http://p> _:b . _:b <http://p> _:c . _:c <http://p> _:d ."
      "_:d <http://p> _:e . _:e <http://p> _:f . _:f <http://p> _:a .");
  auto c = parseQuads(
      "_:x <http://p> _:y . _:y <http://p> _:z . _:z <http://p> _:x ."
      "_:u <http://p> _:v . _:v <http://p> _:w . _:w <http://p> _:u .");
  EXPECT_FALSE(isomorphic(a, b));
  EXPECT_TRUE(isomorphic(a, c));
}

TEST(Isomorphism, LiteralsCompareExactlyAndGraphsCount) {
  EXPECT_FALSE(isomorphic(parseQuads("<http://s> <http://p> 01 ."),
                          parseQuads("<http://s> <http://p> 1 .")));
  EXPECT_FALSE(isomorphic(parseQuads("<http://g> { <http://s> <http://p> 1 }"),
                          parseQuads("<http://s> <http://p> 1 .")));
  EXPECT_TRUE(isomorphic(parseQuads("<http://s> <http://p> \"a\"@EN ."),
                         parseQuads("<http://s> <http://p> \"a\"@en .")));
}
