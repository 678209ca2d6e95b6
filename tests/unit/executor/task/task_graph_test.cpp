// SPDX-License-Identifier: MIT
// Task graphs: NodeSpec <-> RDF round trips, hand-written Turtle, JSON submissions, errors.
#include "executor/task/task_graph.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "executor/task/json_task.h"
#include "storage/rdf_syntax.h"

namespace rkg::executor::task {
namespace {

using storage::Term;

const Vocabulary kVocab;

TripleSet parseTurtle(std::string_view text) {
  TripleSet out;
  storage::ParseOptions options;
  options.syntax = storage::RdfSyntax::TriG;
  storage::parseString(text, options,
                       [&](const storage::TermView& s, const storage::TermView& p,
                           const storage::TermView& o, const storage::TermView&) {
                         out.add(Term::fromView(s), Term::fromView(p), Term::fromView(o));
                       });
  return out;
}

bt::NodeSpec exampleTree() {
  bt::NodeSpec grip{"Grip", "grip", {{"width", "0.08"}}, {}};
  bt::NodeSpec align{"ServoConstraint",
                     "align",
                     {{"constraint", "p2p"},
                      {"tolerance", "2.0"},
                      {"targets", "https://w3id.org/rkg/kgr#Apple_2"},
                      {"features",
                       "320 240 https://w3id.org/rkg/kgr#robot_1;412.5 198 "
                       "https://w3id.org/rkg/kgr#Apple_2"}},
                     {}};
  bt::NodeSpec par{"ServoConstraint", "parallelLines", {{"constraint", "par"}}, {}};
  bt::NodeSpec both{"Parallel", "both", {{"successThreshold", "-1"}}, {align, par}};
  bt::NodeSpec retry{"Retry", "retry", {{"numAttempts", "3"}}, {grip}};
  return bt::NodeSpec{"Sequence", "root", {}, {both, retry}};
}

TaskDescription exampleTask() {
  TaskDescription t;
  t.iri = kVocab.kgr("task_7");
  t.contextIri = kVocab.kgr("ctx_7");
  t.contextLabel = "apple to bowl";
  t.objects = {{kVocab.kgr("Apple_2"), "apple", {"http://dbpedia.org/resource/Apple"}},
               {kVocab.kgr("Bowl_1"), "", {"http://dbpedia.org/resource/Bowl"}}};
  t.actor = kVocab.kgr("robot_1");
  t.place = kVocab.kgr("kitchen_table");
  t.controlMode = kVocab.kgs("VelocityControl");
  t.combination = kVocab.kgs("ParallelCombination");
  t.tickRate = 10.0;
  t.state = kVocab.state(TaskState::Queued);
  t.tree = exampleTree();
  return t;
}

TEST(TaskGraph, SpecToRdfAndBack) {
  TaskGraphCodec codec;
  TaskDescription task = exampleTask();
  TripleSet rdf = codec.toRdf(task);
  TaskDescription back = codec.fromRdf(rdf);
  ASSERT_TRUE(back.tree.has_value());
  EXPECT_EQ(bt::toString(*back.tree), bt::toString(*task.tree));
  EXPECT_EQ(*back.tree, *task.tree);
  EXPECT_EQ(back.objects, task.objects);
  EXPECT_EQ(back.contextLabel, "apple to bowl");
  EXPECT_EQ(back.actor, task.actor);
  EXPECT_EQ(back.place, task.place);
  EXPECT_EQ(back.controlMode, task.controlMode);
  EXPECT_EQ(back.combination, task.combination);
  EXPECT_DOUBLE_EQ(back.tickRate, 10.0);
  EXPECT_EQ(back.state, task.state);
  EXPECT_EQ(back.nodeIris.at("align"), kVocab.revt("task_7_align"));
  // And the triples of the description read back are the same triples.
  EXPECT_EQ(codec.toRdf(back).sorted(), rdf.sorted());
}

TEST(TaskGraph, WritesThePapersVocabulary) {
  TaskGraphCodec codec;
  TripleSet rdf = codec.toRdf(exampleTask());
  auto has = [&](const std::string& s, const std::string& p, const Term& o) {
    for (const Triple& t : rdf.triples())
      if (t.s == Term::iri(s) && t.p == Term::iri(p) && t.o == o) return true;
    return false;
  };
  const std::string type = Vocabulary::rdf("type");
  const std::string align = kVocab.revt("task_7_align");
  EXPECT_TRUE(
      has(kVocab.kgr("task_7"), kVocab.kgs("hasRootNode"), Term::iri(kVocab.revt("task_7_root"))));
  EXPECT_TRUE(has(kVocab.revt("task_7_root"), type, Term::iri(kVocab.kgs("SequenceNodeEvent"))));
  EXPECT_TRUE(has(kVocab.revt("task_7_both"), type, Term::iri(kVocab.kgs("ParallelNodeEvent"))));
  EXPECT_TRUE(has(kVocab.revt("task_7_retry"), type, Term::iri(kVocab.kgs("RetryNodeEvent"))));
  EXPECT_TRUE(has(kVocab.revt("task_7_retry"), kVocab.kgs("numAttempts"),
                  Term::literal("3", Vocabulary::xsd("integer"))));
  EXPECT_TRUE(has(align, type, Term::iri(kVocab.kgs("P2PConstraintEvent"))));
  EXPECT_TRUE(has(align, kVocab.kgs("hasTarget"), Term::iri(kVocab.kgr("Apple_2"))));
  EXPECT_TRUE(has(align, kVocab.kgs("childIndex"), Term::literal("0", Vocabulary::xsd("integer"))));
  EXPECT_TRUE(
      has(align + "_f2", kVocab.kgs("u"), Term::literal("412.5", Vocabulary::xsd("double"))));
  EXPECT_TRUE(has(align + "_f2", kVocab.kgs("featureOf"), Term::iri(kVocab.kgr("Apple_2"))));
  EXPECT_TRUE(
      has(kVocab.revt("task_7_grip_p_width"), kVocab.kgs("parameterValue"), Term::literal("0.08")));
  EXPECT_TRUE(has(kVocab.kgr("Apple_2"), Vocabulary::owl("sameAs"),
                  Term::iri("http://dbpedia.org/resource/Apple")));
}

constexpr std::string_view kHandWritten = R"(
@prefix kgs: <https://w3id.org/rkg/kgs#> . @prefix kgr: <https://w3id.org/rkg/kgr#> .
@prefix revt: <https://w3id.org/rkg/revt#> . @prefix sem: <http://semanticweb.cs.vu.nl/2009/11/sem/> .
@prefix owl: <http://www.w3.org/2002/07/owl#> . @prefix dbr: <http://dbpedia.org/resource/> .
@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
kgr:task_9 a kgs:Task ; kgs:hasContext kgr:ctx_9 ; kgs:usesObject kgr:Apple_2 ;
    kgs:hasRootNode revt:Root_9 ; kgs:hasControlMode kgs:VelocityControl ;
    kgs:tickRate 1.0 ; sem:hasActor kgr:robot_1 ; kgs:hasTaskState kgs:Queued .
kgr:ctx_9 a kgs:Context ; rdfs:label "apple to bowl" .
kgr:Apple_2 a kgs:Object ; owl:sameAs dbr:Apple .
revt:Root_9 a kgs:SequenceNodeEvent ; kgs:hasChild revt:Align_9 , revt:Grip_9 .
revt:Grip_9 a kgs:ActionNodeEvent ; kgs:nodeType "Grip" ; kgs:childIndex 1 ;
    kgs:hasParameter [ kgs:parameterName "width" ; kgs:parameterValue 0.08 ] .
revt:Align_9 a kgs:P2PConstraintEvent ; kgs:childIndex 0 ; kgs:hasTarget kgr:Apple_2 ;
    kgs:tolerance 2.0 ;
    kgs:hasFeature [ kgs:featureIndex 2 ; kgs:u 412.5 ; kgs:v 198.0 ; kgs:featureOf kgr:Apple_2 ] ,
                   [ kgs:featureIndex 1 ; kgs:u 320.0 ; kgs:v 240.0 ] .
)";

TEST(TaskGraph, ReadsAHandWrittenGraph) {
  TaskGraphCodec codec;
  TaskDescription task = codec.fromRdf(parseTurtle(kHandWritten));
  EXPECT_EQ(task.id(), "task_9");
  ASSERT_TRUE(task.tree);
  EXPECT_EQ(bt::toString(*task.tree),
            "(Sequence Root_9 (ServoConstraint Align_9 constraint=p2p "
            "features=\"320.0 240.0;412.5 198.0 https://w3id.org/rkg/kgr#Apple_2\" "
            "targets=https://w3id.org/rkg/kgr#Apple_2 tolerance=2.0) (Grip Grip_9 width=0.08))");
  EXPECT_EQ(task.nodeIris.at("Grip_9"), kVocab.revt("Grip_9"));
  ASSERT_EQ(task.objects.size(), 1u);
  EXPECT_EQ(task.objects[0].sameAs, std::vector<std::string>{"http://dbpedia.org/resource/Apple"});
  // Written back and read again, the description is the same.
  EXPECT_EQ(codec.fromRdf(codec.toRdf(task)), task);
}

TEST(TaskGraph, StoreRoundTrip) {
  auto path = std::filesystem::temp_directory_path() / "rkg_task_graph_test.db";
  std::filesystem::remove(path);
  TaskGraphCodec codec;
  TaskDescription task = exampleTask();
  {
    storage::QuadStore store(path.string());
    TripleSet rdf = codec.toRdf(task);
    auto w = store.write();
    storage::TermId g = w.intern(Term::iri(kVocab.taskGraph("task_7")));
    for (const Triple& t : rdf.triples())
      w.insert({w.intern(t.s), w.intern(t.p), w.intern(t.o), g});
    w.commit();
    auto r = store.read();
    TaskDescription back = codec.fromRdf(TripleSet::fromGraph(r, g));
    EXPECT_EQ(*back.tree, *task.tree);
    EXPECT_EQ(TripleSet::fromGraph(r, g).sorted(), rdf.sorted());
  }
  std::filesystem::remove(path);
}

std::string errorOf(std::string_view turtle, const bt::NodeRegistry* registry = nullptr) {
  std::string prefixes =
      "@prefix kgs: <https://w3id.org/rkg/kgs#> . @prefix kgr: <https://w3id.org/rkg/kgr#> . "
      "@prefix revt: <https://w3id.org/rkg/revt#> .\n"
      "kgr:t a kgs:Task ; kgs:hasRootNode revt:R .\n";
  TaskGraphCodec codec({}, registry);
  try {
    codec.fromRdf(parseTurtle(prefixes + std::string(turtle)));
  } catch (const TaskGraphError& e) {
    return e.what();
  }
  return "no error";
}

TEST(TaskGraph, InvalidTreesNameTheNodeAndTheProblem) {
  const std::string r = "https://w3id.org/rkg/revt#";
  EXPECT_EQ(errorOf("revt:R a kgs:SequenceNodeEvent ; kgs:hasChild revt:A . "
                    "revt:A kgs:nodeType \"AlwaysSuccess\" ."),
            r + "A: is a child without kgs:childIndex");
  EXPECT_EQ(errorOf("revt:R a kgs:SequenceNodeEvent ; kgs:hasChild revt:A, revt:B . "
                    "revt:A kgs:nodeType \"AlwaysSuccess\" ; kgs:childIndex 0 . "
                    "revt:B kgs:nodeType \"AlwaysSuccess\" ; kgs:childIndex 0 ."),
            r + "R: children <" + r + "A> and <" + r + "B> have the same kgs:childIndex 0");
  EXPECT_EQ(errorOf("revt:R a kgs:SequenceNodeEvent ; kgs:hasChild revt:A . "
                    "revt:A a kgs:InverterNodeEvent ; kgs:childIndex 0 ; kgs:hasChild revt:R . "
                    "revt:R kgs:childIndex 0 ."),
            r + "R: is its own ancestor (a cycle)");
  EXPECT_EQ(errorOf("revt:R a kgs:SequenceNodeEvent ; kgs:hasChild revt:A, revt:B . "
                    "revt:A a kgs:InverterNodeEvent ; kgs:childIndex 0 ; kgs:hasChild revt:C . "
                    "revt:B a kgs:InverterNodeEvent ; kgs:childIndex 1 ; kgs:hasChild revt:C . "
                    "revt:C kgs:nodeType \"AlwaysSuccess\" ; kgs:childIndex 0 ."),
            r + "C: has more than one parent (kgs:hasChild)");
  EXPECT_EQ(errorOf("revt:R a kgs:ActionNodeEvent ."),
            r + "R: has no kgs:nodeType and its class <https://w3id.org/rkg/kgs#ActionNodeEvent> "
                "does not imply one");
  EXPECT_EQ(errorOf("revt:R a kgs:RetryNodeEvent ; kgs:numAttempts \"three\" ."),
            r + "R: kgs:numAttempts \"three\" is not a number");
  bt::NodeRegistry registry = bt::NodeRegistry::withBuiltins();
  EXPECT_EQ(errorOf("revt:R kgs:nodeType \"Teleport\" .", &registry),
            r + "R: unknown node type \"Teleport\"");
  TaskGraphCodec codec;
  EXPECT_THROW(codec.fromRdf(parseTurtle("<http://x/a> <http://x/b> <http://x/c> .")),
               TaskGraphError);
}

TEST(JsonTask, ParsesASubmission) {
  TaskDescription t = parseJsonTask(R"({
    "context": "apple to bowl",
    "objects": [{"name": "Bowl_1", "dbpedia": "Bowl"}, {"name": "Apple_2", "dbpedia": "Apple"}],
    "actor": "robot_1", "place": "kitchen_table", "controlMode": "velocity",
    "combination": "parallel", "tickRate": 5,
    "tree": {"type": "Sequence", "name": "root", "children": [
      {"type": "ServoConstraint", "params": {"constraint": "p2p", "tolerance": 2.5,
        "targets": ["Apple_2"], "features": [{"u": 320, "v": 240, "of": "robot_1"},
                                              {"u": 412.5, "v": 198}]}},
      {"type": "Retry", "params": {"numAttempts": 3}, "children": [{"type": "AlwaysSuccess"}]}]}
  })",
                                    kVocab, "task_3");
  EXPECT_EQ(t.iri, kVocab.kgr("task_3"));
  EXPECT_EQ(t.contextLabel, "apple to bowl");
  ASSERT_EQ(t.objects.size(), 2u);
  EXPECT_EQ(t.objects[0].iri, kVocab.kgr("Apple_2"));
  EXPECT_EQ(t.objects[0].sameAs[0], "http://dbpedia.org/resource/Apple");
  EXPECT_EQ(t.controlMode, kVocab.kgs("VelocityControl"));
  EXPECT_DOUBLE_EQ(t.tickRate, 5.0);
  ASSERT_TRUE(t.tree);
  EXPECT_EQ(bt::toString(*t.tree),
            "(Sequence root (ServoConstraint ServoConstraint_1 constraint=p2p "
            "features=\"320 240 https://w3id.org/rkg/kgr#robot_1;412.5 198\" "
            "targets=https://w3id.org/rkg/kgr#Apple_2 tolerance=2.5) "
            "(Retry Retry_2 numAttempts=3 (AlwaysSuccess AlwaysSuccess_3)))");
  // The JSON task survives the trip through RDF.
  TaskGraphCodec codec;
  EXPECT_EQ(*codec.fromRdf(codec.toRdf(t)).tree, *t.tree);
}

TEST(JsonTask, ErrorsNameTheJsonPath) {
  auto err = [](std::string_view json) {
    try {
      parseJsonTask(json, kVocab, "t");
    } catch (const TaskGraphError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_TRUE(err("{").starts_with("$: not JSON"));
  EXPECT_EQ(err(R"({"colour": 1})"), "$: unknown key \"colour\"");
  EXPECT_EQ(err(R"({"tree": {"type": "Sequence", "children": [{"name": "x"}]}})"),
            "$.tree.children[0]: needs a \"type\" string");
  EXPECT_EQ(err(R"({"controlMode": "fast"})"),
            "$.controlMode: must be \"velocity\" or \"waypoint\"");
  EXPECT_EQ(err(R"({"tickRate": -1})"), "$.tickRate: must be a rate in (0, 1e5] Hz");
  EXPECT_EQ(err(R"({"tree": {"type": "A", "params": {"x": [1]}}})"),
            "$.tree.params.x: must be a string, number or boolean");
  EXPECT_EQ(requestedJsonId(R"({"id": "task_42"})"), "task_42");
  EXPECT_EQ(err(R"({"scene": 3})"),
            "$.scene: must be the plain name of a file of the scenes folder ([A-Za-z0-9_.-], no "
            "path), not 3");
  EXPECT_EQ(err(R"({"scene": "../x.json"})"),
            "$.scene: must be the plain name of a file of the scenes folder ([A-Za-z0-9_.-], no "
            "path), not \"../x.json\"");
  EXPECT_EQ(err(R"({"tree": {"type": "Sequence", "name": "a/b"}})"),
            "$.tree.name: must be a name of letters, digits, '_', '-' and '.', not \"a/b\"");
  EXPECT_EQ(err(R"({"tree": {"type": "Sleep", "params": {"sleepMs": "10"}}})"),
            "$.tree.params.sleepMs: must be a number (parameter sleepMs of Sleep), not string "
            "\"10\"");
  EXPECT_EQ(err(R"({"seed": -2})"), "$.seed: must be a non-negative integer");
  // What would not read back as itself is refused (found by tests/fuzz/task_json_fuzz.cpp).
  EXPECT_EQ(err(R"({"tree": {"type": "A", "params": {"a b": 1}}})"),
            "$.tree.params.a b: a parameter name is letters, digits and '_'");
  EXPECT_EQ(err(R"({"tree": {"type": "A", "params": {"targets": "Apple_2"}}})"),
            "$.tree.params.targets: must be an array of object names");
  EXPECT_EQ(err(R"({"tree": {"type": "A", "params": {"targets": ["a\tb"]}}})"),
            "$.tree.params.targets[0]: \"a\tb\" is not a valid name");
}

TEST(TaskGraph, ParametersThatWouldNotReadBackAreRefused) {
  TaskGraphCodec codec;
  TaskDescription t = exampleTask();
  t.tree->children[0].children[1].params.set("constraint", "p2$p");
  EXPECT_THROW(codec.toRdf(t), TaskGraphError);
  t = exampleTask();
  t.tree->children[0].children[1].params.set("tolerance", "abc");
  try {
    codec.toRdf(t);
    ADD_FAILURE() << "written";
  } catch (const TaskGraphError& e) {
    EXPECT_EQ(e.problem(), "parameter tolerance: \"abc\" is not a number");
  }
}

TEST(TaskGraph, NodeClassesComeFromTheRegistry) {
  bt::NodeRegistry registry = bt::NodeRegistry::withBuiltins();
  registry.addStatefulAction(
      "Wipe", [](const bt::NodeSpec&) -> std::unique_ptr<bt::StatefulAction> { return nullptr; },
      bt::NodeManifest{"WipeNodeEvent", std::nullopt, "wipes"});
  registry.addCondition("Holds", [](bt::TickContext&, const bt::NodeParams&) { return true; });
  const TaskGraphCodec codec(kVocab, &registry);
  EXPECT_EQ(codec.nodeClass({"Wipe", "w", {}, {}}), kVocab.kgs("WipeNodeEvent"));
  EXPECT_EQ(codec.nodeClass({"Holds", "h", {}, {}}), kVocab.kgs("ConditionNodeEvent"));
  EXPECT_EQ(codec.nodeClass({"ReactiveSequence", "s", {}, {}}), kVocab.kgs("SequenceNodeEvent"));
  EXPECT_EQ(codec.nodeClass({"Unknown", "u", {}, {}}), kVocab.kgs("ActionNodeEvent"));
  // A class without kgs:nodeType reads as the first type registered with it.
  const TaskDescription t = codec.fromRdf(parseTurtle(R"(
    @prefix kgs: <https://w3id.org/rkg/kgs#> . @prefix kgr: <https://w3id.org/rkg/kgr#> .
    @prefix revt: <https://w3id.org/rkg/revt#> .
    kgr:t a kgs:Task ; kgs:hasRootNode revt:t_root .
    revt:t_root a kgs:FallbackNodeEvent ; kgs:hasChild revt:t_w .
    revt:t_w a kgs:WipeNodeEvent ; kgs:childIndex 0 .)"));
  ASSERT_TRUE(t.tree);
  EXPECT_EQ(bt::toString(*t.tree), "(Fallback root (Wipe w))");
}

TEST(JsonTask, SceneTravelsAsTheInitialFrame) {
  TaskDescription t = parseJsonTask(
      R"({"context": "grasp the pen", "scene": "marker_pen.json", "seed": 7})", kVocab, "t9");
  EXPECT_EQ(t.scene, "marker_pen.json");
  EXPECT_EQ(t.sceneSeed, 7u);
  TaskGraphCodec codec;
  const TripleSet rdf = codec.toRdf(t);
  // As the knowledge base's experiences record it: kb:initialFrame [kb:sceneFile; kb:sceneSeed].
  const storage::Term* frame = rdf.object(storage::Term::iri(t.iri), kVocab.kb("initialFrame"));
  ASSERT_NE(frame, nullptr);
  ASSERT_NE(rdf.object(*frame, kVocab.kb("sceneFile")), nullptr);
  EXPECT_EQ(rdf.object(*frame, kVocab.kb("sceneFile"))->value, "marker_pen.json");
  const TaskDescription back = codec.fromRdf(rdf);
  EXPECT_EQ(back.scene, "marker_pen.json");
  EXPECT_EQ(back.sceneSeed, 7u);
  // A task without a scene writes no frame.
  t.scene.clear();
  EXPECT_EQ(codec.toRdf(t).object(storage::Term::iri(t.iri), kVocab.kb("initialFrame")), nullptr);
}

}  // namespace
}  // namespace rkg::executor::task
