// SPDX-License-Identifier: MIT
// The node registry: validation messages, names and ids, and the description round trip.
#include "tests/unit/executor/bt/bt_test_support.h"

namespace rkg::executor::bt::test {
namespace {

using RegistryTest = BtTest;

std::string buildError(BtTest& fixture, const NodeSpec& spec) {
  try {
    (void)fixture;
    NodeRegistry r = NodeRegistry::withBuiltins();
    r.addStatefulAction("Script",
                        [](const NodeSpec&) -> std::unique_ptr<StatefulAction> { return nullptr; });
    r.build(spec);
  } catch (const BuildError& e) {
    return e.what();
  }
  return "";
}

TEST_F(RegistryTest, BuiltinsAreRegistered) {
  for (const char* type : {"Sequence", "ReactiveSequence", "Fallback", "ReactiveFallback",
                           "Parallel", "Inverter", "ForceSuccess", "ForceFailure", "Retry",
                           "Repeat", "Timeout", "AlwaysSuccess", "AlwaysFailure"}) {
    EXPECT_TRUE(registry.contains(type)) << type;
  }
  EXPECT_EQ(registry.find("Retry")->kind, NodeKind::Decorator);
  EXPECT_EQ(registry.find("Parallel")->kind, NodeKind::Control);
  EXPECT_FALSE(registry.find("Retry")->summary.empty());
}

TEST_F(RegistryTest, ErrorsNameTheNodeAndTheProblem) {
  EXPECT_EQ(buildError(*this, N("Sequence", "seq", {N("Grip", "grip")})),
            "node 'grip' (Grip): unknown node type 'Grip'");
  EXPECT_EQ(buildError(*this, N("Sequence", "", {N("AlwaysSuccess", ""), N("Grip", "")})),
            "node Grip at /1: unknown node type 'Grip'");
  EXPECT_EQ(
      buildError(*this, N("Inverter", "inv", {N("AlwaysSuccess", "a"), N("AlwaysSuccess", "b")})),
      "node 'inv' (Inverter): a decorator takes exactly one child, got 2");
  EXPECT_EQ(buildError(*this, N("Sequence", "seq")),
            "node 'seq' (Sequence): a control node needs at least one child");
  EXPECT_EQ(buildError(*this, N("AlwaysSuccess", "ok", {N("AlwaysSuccess", "a")})),
            "node 'ok' (AlwaysSuccess): Action nodes take no children, got 1");
  EXPECT_EQ(buildError(*this, N("Retry", "r", {N("AlwaysSuccess", "a")}, {{"numAttempt", "3"}})),
            "node 'r' (Retry): unknown parameter 'numAttempt' (Retry accepts: numAttempts)");
  EXPECT_EQ(
      buildError(*this, N("Retry", "r", {N("AlwaysSuccess", "a")}, {{"numAttempts", "three"}})),
      "node 'r' (Retry): parameter 'numAttempts' must be an integer, got 'three'");
  EXPECT_EQ(buildError(*this, N("Sequence", "x", {N("AlwaysSuccess", "x")})),
            "node name 'x' is used twice");
  EXPECT_EQ(buildError(*this, N("Script", "s")), "node 's' (Script): the factory made no action");
  EXPECT_EQ(buildError(*this, N("", "")), "node <no type> at /: unknown node type ''");
}

TEST_F(RegistryTest, NodesGetPreorderIdsDefaultNamesAndParents) {
  Tree t = build(N("Sequence", "", {N("Fallback", "", {A("a", "S"), A("b", "S")}), A("c", "S")}));
  ASSERT_EQ(t.nodes().size(), 5u);
  std::vector<std::string> names;
  for (const Node* n : t.nodes()) names.push_back(n->name());
  EXPECT_EQ(names, (std::vector<std::string>{"Sequence_0", "Fallback_1", "a", "b", "c"}));
  for (std::size_t i = 0; i < t.nodes().size(); ++i) EXPECT_EQ(t.nodes()[i]->id(), i);
  EXPECT_EQ(t.find("b")->parent(), t.find("Fallback_1"));
  EXPECT_EQ(t.find("b")->childIndex(), 1u);
  EXPECT_EQ(t.find("c")->childIndex(), 1u);
  EXPECT_EQ(t.root().parent(), nullptr);
  EXPECT_EQ(&t.root(), t.nodes()[0]);
  EXPECT_EQ(t.find("nobody"), nullptr);
  EXPECT_EQ(t.find("a")->params().getString("script"), "S");
}

TEST_F(RegistryTest, TheDescriptionRoundTrips) {
  const NodeSpec spec =
      N("Sequence", "task",
        {N("Retry", "retry", {A("grip", "F|S")}, {{"numAttempts", "3"}}),
         N("Parallel", "", {A("p2p", "RS"), A("par", "S")}, {{"successThreshold", "-1"}}),
         N("Timeout", "to", {C("done", "done")}, {{"timeoutMs", "1500"}})});
  Tree t = build(spec);
  NodeSpec out = t.spec();
  EXPECT_EQ(out.children[1].name, "Parallel_3");
  NodeSpec named = spec;
  named.children[1].name = "Parallel_3";
  EXPECT_EQ(out, named);
  EXPECT_EQ(build(out).spec(), out);
  EXPECT_EQ(
      toString(out),
      "(Sequence task (Retry retry numAttempts=3 (Script grip script=F|S)) "
      "(Parallel Parallel_3 successThreshold=-1 (Script p2p script=RS) (Script par script=S)) "
      "(Timeout to timeoutMs=1500 (Flag done key=done)))");
}

TEST_F(RegistryTest, PrintedFormQuotesWhatNeedsQuoting) {
  EXPECT_EQ(toString(N("Say", "say it", {}, {{"text", "hello \"world\""}})),
            "(Say \"say it\" text=\"hello \\\"world\\\"\")");
}

TEST_F(RegistryTest, TypesAreRegisteredOnce) {
  EXPECT_THROW(registry.addAction("Sequence",
                                  [](TickContext&, const NodeParams&) { return Status::Success; }),
               BtError);
  EXPECT_THROW(registry.add(NodeType{"NoBuilder", NodeKind::Action, "", std::nullopt, {}, ""}),
               BtError);
  EXPECT_THROW(registry.add(NodeType{"", NodeKind::Action, "", std::nullopt,
                                     [](const NodeSpec&) { return std::unique_ptr<Node>(); }, ""}),
               BtError);
}

TEST_F(RegistryTest, FreeFormParametersAreAcceptedWhenTheTypeSaysSo) {
  registry.addAction("Move", [](TickContext&, const NodeParams&) { return Status::Success; });
  Tree t = build(N("Move", "move", {}, {{"x", "0.3"}, {"frame", "base"}}));
  EXPECT_EQ(t.root().params().getDouble("x"), 0.3);
}

TEST_F(RegistryTest, ABuilderOfTheWrongKindIsAProgrammingError) {
  registry.add(NodeType{"Liar", NodeKind::Condition, "", std::nullopt,
                        [](const NodeSpec&) -> std::unique_ptr<Node> {
                          return std::make_unique<ActionNode>(
                              [](TickContext&, const NodeParams&) { return Status::Success; });
                        },
                        ""});
  try {
    build(N("Liar", "liar"));
    FAIL();
  } catch (const BuildError&) {
    FAIL() << "not a BuildError: the description is fine, the registration is not";
  } catch (const BtError& e) {
    EXPECT_NE(std::string(e.what()).find("Liar"), std::string::npos);
  }
}

TEST_F(RegistryTest, TypeNamesAreSorted) {
  std::vector<std::string> names = registry.typeNames();
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  EXPECT_NE(std::find(names.begin(), names.end(), "Script"), names.end());
}

}  // namespace
}  // namespace rkg::executor::bt::test

namespace rkg::executor::bt::test {
namespace {

TEST_F(RegistryTest, EachTypeStatesItsClassAndParametersOnce) {
  EXPECT_EQ(registry.find("Sequence")->rdfClass, "SequenceNodeEvent");
  EXPECT_EQ(registry.find("ReactiveFallback")->rdfClass, "FallbackNodeEvent");
  EXPECT_EQ(registry.find("Sleep")->rdfClass, "ActionNodeEvent");
  // The first type registered with a class is the one the class implies; generic classes
  // imply none.
  EXPECT_EQ(registry.typeOfClass("SequenceNodeEvent")->name, "Sequence");
  EXPECT_EQ(registry.typeOfClass("FallbackNodeEvent")->name, "Fallback");
  EXPECT_EQ(registry.typeOfClass("TimeoutNodeEvent")->name, "Timeout");
  EXPECT_EQ(registry.typeOfClass("ActionNodeEvent"), nullptr);
  EXPECT_EQ(registry.typeOfClass("NoSuchNodeEvent"), nullptr);
  const ParamSpec* ms = registry.find("Timeout")->parameter("timeoutMs");
  ASSERT_NE(ms, nullptr);
  EXPECT_EQ(ms->type, ParamType::Number);
  EXPECT_TRUE(ms->required);
  EXPECT_EQ(registry.find("Retry")->parameter("numAttempts")->type, ParamType::Integer);
  EXPECT_EQ(registry.find("Retry")->parameter("numCycles"), nullptr);
  // A new type with a class of its own: the class comes from its registration.
  registry.addStatefulAction(
      "Wipe", [](const NodeSpec&) -> std::unique_ptr<StatefulAction> { return nullptr; },
      NodeManifest{"WipeNodeEvent",
                   std::vector<ParamSpec>{{"strokes", ParamType::Integer, true, 1.0, 10.0}},
                   "wipes"});
  EXPECT_EQ(registry.find("Wipe")->rdfClass, "WipeNodeEvent");
  EXPECT_EQ(registry.typeOfClass("WipeNodeEvent")->name, "Wipe");
  EXPECT_THROW(registry.add({"Twice", NodeKind::Action, "", stringParams({"a", "a"}),
                             [](const NodeSpec&) -> std::unique_ptr<Node> { return nullptr; }, ""}),
               BtError);
}

TEST_F(RegistryTest, ParameterValuesAreCheckedAgainstTheirDeclaration) {
  auto check = [](const ParamSpec& p, const std::string& v) -> std::string {
    try {
      NodeRegistry::checkValue(p, v);
    } catch (const BuildError& e) {
      return e.what();
    }
    return "";
  };
  const ParamSpec count{"count", ParamType::Integer, false, 1.0, 10.0};
  EXPECT_EQ(check(count, "3"), "");
  EXPECT_EQ(check(count, "10"), "");
  EXPECT_EQ(check(count, "11"), "parameter 'count' must be >= 1 and <= 10, got '11'");
  EXPECT_EQ(check(count, "0"), "parameter 'count' must be >= 1 and <= 10, got '0'");
  EXPECT_EQ(check(count, "2.5"), "parameter 'count' must be an integer, got '2.5'");
  const ParamSpec ms{"ms", ParamType::Number, true, 0.0, std::nullopt, true};
  EXPECT_EQ(check(ms, "0.5"), "");
  EXPECT_EQ(check(ms, "0"), "parameter 'ms' must be > 0, got '0'");
  EXPECT_EQ(check(ms, "nan"), "parameter 'ms' must be a finite number, got 'nan'");
  EXPECT_EQ(check(ms, "1e400"), "parameter 'ms' must be a number, got '1e400'");
  EXPECT_EQ(check(ms, "ten"), "parameter 'ms' must be a number, got 'ten'");
  EXPECT_EQ(check({"on", ParamType::Boolean}, "yes"),
            "parameter 'on' must be true or false, got 'yes'");
  EXPECT_EQ(check({"label"}, "anything at all"), "");
  // Through build: the node is named, and a required parameter must be there.
  EXPECT_EQ(buildError(*this, N("Sleep", "nap", {}, {{"sleepMs", "-1"}})),
            "node 'nap' (Sleep): parameter 'sleepMs' must be > 0 and <= 9000000000000, got '-1'");
  EXPECT_EQ(buildError(*this, N("Sleep", "nap")),
            "node 'nap' (Sleep): parameter 'sleepMs' is required");
}

TEST_F(RegistryTest, TreesPastTheLimitsAreRefusedBeforeTheyAreBuilt) {
  NodeSpec deep = N("AlwaysSuccess", "leaf");
  for (int i = 0; i < 10000; ++i) deep = N("Inverter", "", {std::move(deep)});
  try {
    registry.build(deep);
    ADD_FAILURE() << "built";
  } catch (const TreeLimitExceeded& e) {
    EXPECT_STREQ(e.what(), "the tree is deeper than max-tree-depth 64");
  }
  EXPECT_THROW(checkLimits(deep, {}), TreeLimitExceeded);
  EXPECT_NO_THROW(checkLimits(deep, {.maxDepth = 10001, .maxNodes = 10001}));
  registry.setLimits({.maxDepth = 2, .maxNodes = 3});
  EXPECT_NO_THROW(
      registry.build(N("Sequence", "s", {N("AlwaysSuccess", "a"), N("AlwaysSuccess", "b")})));
  try {
    registry.build(N("Sequence", "s",
                     {N("AlwaysSuccess", "a"), N("AlwaysSuccess", "b"), N("AlwaysSuccess", "c")}));
    ADD_FAILURE() << "built";
  } catch (const TreeLimitExceeded& e) {
    EXPECT_STREQ(e.what(), "the tree has more nodes than max-tree-nodes 3");
  }
  EXPECT_THROW(registry.build(N("Inverter", "i", {N("Inverter", "j", {N("AlwaysSuccess", "a")})})),
               TreeLimitExceeded);
}

}  // namespace
}  // namespace rkg::executor::bt::test
