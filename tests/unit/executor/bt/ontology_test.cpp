// SPDX-License-Identifier: MIT
// Parses every Turtle file in ontology/ with the project's RDF parser and checks the schema's
// structure: declared classes and properties, domains and ranges, labels and comments, the
// event hierarchy under sem:Event, the status individuals, and agreement with the engine's
// built-in node types and the documented default namespaces.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "executor/bt/registry.h"
#include "storage/rdf_syntax.h"
#include "storage/term.h"

namespace rkg::executor::bt::test {
namespace {

namespace fs = std::filesystem;
using storage::Term;
using storage::TermView;

const std::string kRdf = "http://www.w3.org/1999/02/22-rdf-syntax-ns#";
const std::string kRdfs = "http://www.w3.org/2000/01/rdf-schema#";
const std::string kOwl = "http://www.w3.org/2002/07/owl#";
const std::string kXsd = "http://www.w3.org/2001/XMLSchema#";
const std::string kSem = "http://semanticweb.cs.vu.nl/2009/11/sem/";
const std::string kSh = "http://www.w3.org/ns/shacl#";
// The documented defaults (ontology/README.md).
const std::string kKgs = "https://w3id.org/rkg/kgs#";
const std::string kKgr = "https://w3id.org/rkg/kgr#";
const std::string kRevt = "https://w3id.org/rkg/revt#";

const std::string kType = kRdf + "type";
const std::string kSubClassOf = kRdfs + "subClassOf";

struct Triple {
  Term s, p, o;
  std::string file;
};

/// The triples of some Turtle documents, with the few look-ups the checks need.
class Graph {
 public:
  void parseFile(const fs::path& path) {
    storage::ParseOptions options{storage::RdfSyntax::Turtle, "file://" + path.string(),
                                  path.filename().string() + "-"};
    storage::parseFile(
        path.string(), options,
        [&](const TermView& s, const TermView& p, const TermView& o, const TermView& g) {
          EXPECT_TRUE(g.value.empty()) << path << ": a quad in a named graph";
          triples_.push_back(
              {Term::fromView(s), Term::fromView(p), Term::fromView(o), path.filename().string()});
        });
  }
  void parseString(const std::string& text) {
    storage::parseString(
        text, {storage::RdfSyntax::Turtle, "", "inline-"},
        [&](const TermView& s, const TermView& p, const TermView& o, const TermView&) {
          triples_.push_back({Term::fromView(s), Term::fromView(p), Term::fromView(o), ""});
        });
  }

  const std::vector<Triple>& triples() const { return triples_; }

  std::vector<Term> objects(const std::string& s, const std::string& p) const {
    std::vector<Term> out;
    for (const Triple& t : triples_) {
      if (t.s.isIri() && t.s.value == s && t.p.value == p) out.push_back(t.o);
    }
    return out;
  }
  std::set<std::string> subjectsOfType(const std::string& type) const {
    std::set<std::string> out;
    for (const Triple& t : triples_) {
      if (t.p.value == kType && t.o.isIri() && t.o.value == type && t.s.isIri()) {
        out.insert(t.s.value);
      }
    }
    return out;
  }
  bool has(const std::string& s, const std::string& p, const std::string& o) const {
    for (const Term& t : objects(s, p)) {
      if (t.value == o) return true;
    }
    return false;
  }
  /// `c` and everything it reaches by rdfs:subClassOf (rdfs:subClassOf* from c).
  std::set<std::string> superClasses(const std::string& c) const {
    std::set<std::string> seen{c};
    std::vector<std::string> todo{c};
    while (!todo.empty()) {
      const std::string x = todo.back();
      todo.pop_back();
      for (const Term& sup : objects(x, kSubClassOf)) {
        if (sup.isIri() && seen.insert(sup.value).second) todo.push_back(sup.value);
      }
    }
    return seen;
  }
  /// The answer to `?e a/rdfs:subClassOf* <cls>` over this graph.
  std::set<std::string> instancesOf(const std::string& cls) const {
    std::set<std::string> out;
    for (const Triple& t : triples_) {
      if (t.p.value == kType && t.o.isIri() && superClasses(t.o.value).count(cls) != 0) {
        out.insert(t.s.value);
      }
    }
    return out;
  }

 private:
  std::vector<Triple> triples_;
};

fs::path ontologyDir() { return fs::path(RKG_SOURCE_DIR) / "ontology"; }

std::vector<fs::path> turtleFiles() {
  std::vector<fs::path> out;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(ontologyDir())) {
    if (e.is_regular_file() && e.path().extension() == ".ttl") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

const Graph& schema() {
  static const Graph g = [] {
    Graph out;
    for (const char* name : {"sem.ttl", "kgs.ttl"}) out.parseFile(ontologyDir() / name);
    return out;
  }();
  return g;
}

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

std::set<std::string> classes(const Graph& g) {
  std::set<std::string> out = g.subjectsOfType(kOwl + "Class");
  for (const std::string& c : g.subjectsOfType(kRdfs + "Class")) out.insert(c);
  return out;
}

std::set<std::string> properties(const Graph& g) {
  std::set<std::string> out;
  for (const char* type : {"ObjectProperty", "DatatypeProperty", "AnnotationProperty"}) {
    for (const std::string& p : g.subjectsOfType(kOwl + type)) out.insert(p);
  }
  for (const std::string& p : g.subjectsOfType(kRdf + "Property")) out.insert(p);
  return out;
}

/// Classes from outside the schema that may be used as a domain or range.
bool isBuiltinType(const std::string& iri) {
  return startsWith(iri, kXsd) || iri == kRdfs + "Literal" || iri == kRdfs + "Resource" ||
         iri == kOwl + "Thing";
}

TEST(OntologyTest, EveryTurtleFileParses) {
  const std::vector<fs::path> files = turtleFiles();
  std::set<std::string> names;
  for (const fs::path& f : files) names.insert(f.filename().string());
  for (const char* required : {"sem.ttl", "kgs.ttl", "prefixes.ttl"}) {
    EXPECT_EQ(names.count(required), 1u) << required;
  }
  for (const fs::path& f : files) {
    Graph g;
    try {
      g.parseFile(f);
    } catch (const storage::SyntaxError& e) {
      ADD_FAILURE() << f << ":" << e.line << ":" << e.column << ": " << e.what();
      continue;
    }
    EXPECT_FALSE(g.triples().empty()) << f;
  }
}

TEST(OntologyTest, EverySuperClassIsDeclared) {
  const std::set<std::string> declared = classes(schema());
  for (const Triple& t : schema().triples()) {
    if (t.p.value != kSubClassOf) continue;
    EXPECT_TRUE(t.o.isIri()) << t.file << ": " << t.s.value << " has an anonymous superclass";
    EXPECT_EQ(declared.count(t.o.value), 1u)
        << t.file << ": " << t.s.value << " rdfs:subClassOf undeclared " << t.o.value;
    EXPECT_EQ(declared.count(t.s.value), 1u) << t.file << ": undeclared class " << t.s.value;
  }
}

TEST(OntologyTest, EveryPropertyHasADeclaredDomainAndRange) {
  const Graph& g = schema();
  const std::set<std::string> declared = classes(g);
  const std::set<std::string> props = properties(g);
  EXPECT_GE(props.size(), 30u);
  for (const std::string& p : props) {
    for (const std::string& which : {kRdfs + "domain", kRdfs + "range"}) {
      const std::vector<Term> values = g.objects(p, which);
      ASSERT_EQ(values.size(), 1u) << p << " needs exactly one " << which;
      const Term& c = values[0];
      EXPECT_TRUE(c.isIri() && (declared.count(c.value) != 0 || isBuiltinType(c.value)))
          << p << " " << which << " " << c.value << " is not a declared class";
    }
    if (g.subjectsOfType(kOwl + "DatatypeProperty").count(p) != 0) {
      const std::string range = g.objects(p, kRdfs + "range")[0].value;
      EXPECT_TRUE(startsWith(range, kXsd) || range == kRdfs + "Literal")
          << p << " is a datatype property with range " << range;
    }
    for (const Term& sup : g.objects(p, kRdfs + "subPropertyOf")) {
      EXPECT_EQ(props.count(sup.value), 1u) << p << " rdfs:subPropertyOf undeclared " << sup.value;
    }
  }
}

TEST(OntologyTest, EveryTermHasALabelAndAComment) {
  const Graph& g = schema();
  std::set<std::string> terms = classes(g);
  for (const std::string& p : properties(g)) terms.insert(p);
  for (const std::string& i : g.subjectsOfType(kOwl + "NamedIndividual")) terms.insert(i);
  for (const std::string& o : g.subjectsOfType(kOwl + "Ontology")) terms.insert(o);
  for (const std::string& t : terms) {
    const std::vector<Term> labels = g.objects(t, kRdfs + "label");
    const std::vector<Term> comments = g.objects(t, kRdfs + "comment");
    EXPECT_EQ(labels.size(), 1u) << t << " needs one rdfs:label";
    EXPECT_EQ(comments.size(), 1u) << t << " needs one rdfs:comment";
    for (const Term& l : labels) EXPECT_TRUE(l.isLiteral() && !l.value.empty()) << t;
    for (const Term& c : comments) EXPECT_TRUE(c.isLiteral() && c.value.size() > 10) << t;
  }
}

TEST(OntologyTest, EveryKgsAndSemTermUsedIsDeclared) {
  const Graph& g = schema();
  std::set<std::string> declared = classes(g);
  for (const std::string& p : properties(g)) declared.insert(p);
  for (const std::string& i : g.subjectsOfType(kOwl + "NamedIndividual")) declared.insert(i);
  for (const std::string& o : g.subjectsOfType(kOwl + "Ontology")) declared.insert(o);
  for (const Triple& t : g.triples()) {
    for (const Term* term : {&t.s, &t.p, &t.o}) {
      if (!term->isIri() || (term == &t.o && t.p.value == kRdfs + "seeAlso")) continue;
      const std::string& v = term->value;
      if (startsWith(v, kKgs) || startsWith(v, kRevt) || startsWith(v, kSem)) {
        EXPECT_EQ(declared.count(v), 1u) << t.file << ": " << v << " is used but not declared";
      }
    }
  }
}

TEST(OntologyTest, NodeEventClassesReachSemEvent) {
  const Graph& g = schema();
  const std::map<std::string, std::string> parents = {
      {"Task", kSem + "Event"},
      {"BtreeNodeEvent", kSem + "Event"},
      {"ActionNodeEvent", kKgs + "BtreeNodeEvent"},
      {"GeometricConstraintEvent", kKgs + "ActionNodeEvent"},
      {"P2PConstraintEvent", kKgs + "GeometricConstraintEvent"},
      {"P2LConstraintEvent", kKgs + "GeometricConstraintEvent"},
      {"L2LConstraintEvent", kKgs + "GeometricConstraintEvent"},
      {"ParConstraintEvent", kKgs + "GeometricConstraintEvent"},
      {"ConditionNodeEvent", kKgs + "BtreeNodeEvent"},
      {"DecoratorNodeEvent", kKgs + "BtreeNodeEvent"},
      {"ControlNodeEvent", kKgs + "BtreeNodeEvent"},
      {"SequenceNodeEvent", kKgs + "ControlNodeEvent"},
      {"FallbackNodeEvent", kKgs + "ControlNodeEvent"},
      {"ParallelNodeEvent", kKgs + "ControlNodeEvent"},
  };
  for (const auto& [local, parent] : parents) {
    EXPECT_TRUE(g.has(kKgs + local, kSubClassOf, parent)) << local << " ⊂ " << parent;
  }
  // Every class named ...Event, and kgs:Task, is an event.
  for (const std::string& c : classes(g)) {
    if (startsWith(c, kKgs) && (c.ends_with("Event") || c == kKgs + "Task")) {
      EXPECT_EQ(g.superClasses(c).count(kSem + "Event"), 1u) << c << " does not reach sem:Event";
    }
  }
  // No cycles: a class reaches itself only trivially.
  for (const std::string& c : classes(g)) {
    for (const Term& sup : g.objects(c, kSubClassOf)) {
      EXPECT_EQ(g.superClasses(sup.value).count(c), 0u) << c << " is in a subclass cycle";
    }
  }
}

TEST(OntologyTest, TickEventsAreFoundThroughSubClassOfStar) {
  Graph g = schema();
  g.parseString(R"(
    @prefix kgs:  <https://w3id.org/rkg/kgs#> .
    @prefix revt: <https://w3id.org/rkg/revt#> .
    @prefix sem:  <http://semanticweb.cs.vu.nl/2009/11/sem/> .
    revt:Align sem:hasSubEvent revt:Align_t0 .
    revt:Align_t0 a kgs:P2PConstraintEvent ; kgs:hasStatus revt:Running .
    revt:Seq_t0 a kgs:SequenceNodeEvent ; kgs:hasStatus revt:Running .
    revt:Retry_t0 a kgs:RetryNodeEvent ; kgs:hasStatus revt:Running .
    revt:Check_t0 a kgs:ConditionNodeEvent ; kgs:hasStatus revt:Success ; kgs:nextEvent revt:Align_t0 .
    revt:task_1 a kgs:Task .
    revt:apple a kgs:Object .
  )");
  const std::set<std::string> events = g.instancesOf(kSem + "Event");
  for (const char* e : {"Align_t0", "Seq_t0", "Retry_t0", "Check_t0", "task_1"}) {
    EXPECT_EQ(events.count(kRevt + e), 1u) << e;
  }
  EXPECT_EQ(events.count(kRevt + "apple"), 0u);
  EXPECT_EQ(g.instancesOf(kKgs + "ActionNodeEvent"), (std::set<std::string>{kRevt + "Align_t0"}));
}

TEST(OntologyTest, StatusesAndEnumerationsAreIndividuals) {
  const Graph& g = schema();
  EXPECT_EQ(g.subjectsOfType(kKgs + "Status"),
            (std::set<std::string>{kRevt + "Success", kRevt + "Running", kRevt + "Failure",
                                   kRevt + "Halted"}));
  EXPECT_EQ(g.subjectsOfType(kKgs + "ControlMode"),
            (std::set<std::string>{kKgs + "WaypointControl", kKgs + "VelocityControl"}));
  EXPECT_EQ(g.subjectsOfType(kKgs + "ConstraintCombination"),
            (std::set<std::string>{kKgs + "SequentialCombination", kKgs + "ParallelCombination"}));
  EXPECT_EQ(g.subjectsOfType(kKgs + "TaskState").size(), 5u);
}

// Node classes come from the registrations (NodeType::rdfClass): every registered type's class
// must be declared by the schema, as a node-event class, and its declared parameters must be
// properties of that class.
TEST(OntologyTest, EveryRegisteredNodeTypeHasASchemaClassAndItsParametersHaveProperties) {
  const Graph& g = schema();
  const std::set<std::string> declared = classes(g);
  const std::set<std::string> props = properties(g);
  NodeRegistry registry = NodeRegistry::withBuiltins();
  ASSERT_GE(registry.typeNames().size(), 14u);
  for (const std::string& name : registry.typeNames()) {
    const NodeType& type = *registry.find(name);
    ASSERT_FALSE(type.rdfClass.empty()) << name;
    const std::string cls = kKgs + type.rdfClass;
    EXPECT_EQ(declared.count(cls), 1u) << name << ": no class " << cls;
    EXPECT_EQ(g.superClasses(cls).count(kKgs + "BtreeNodeEvent"), 1u)
        << name << ": " << cls << " is no kgs:BtreeNodeEvent";
    for (const ParamSpec& param : type.parameters.value_or(std::vector<ParamSpec>{})) {
      EXPECT_EQ(props.count(kKgs + param.name), 1u) << name << ": no property kgs:" << param.name;
      const std::vector<Term> domain = g.objects(kKgs + param.name, kRdfs + "domain");
      ASSERT_EQ(domain.size(), 1u) << "kgs:" << param.name;
      EXPECT_EQ(domain[0].value, cls) << "kgs:" << param.name;
    }
  }
  // The check can fail: a type registered with a class the schema lacks is reported.
  registry.add({"Gizmo", NodeKind::Action, "GizmoNodeEvent", std::vector<ParamSpec>{},
                [](const NodeSpec&) -> std::unique_ptr<Node> { return nullptr; }, ""});
  EXPECT_EQ(declared.count(kKgs + registry.find("Gizmo")->rdfClass), 0u);
  // A type registered without a class gets its kind's generic one, which the schema has.
  registry.addCondition("Holds", [](TickContext&, const NodeParams&) { return true; });
  EXPECT_EQ(registry.find("Holds")->rdfClass, "ConditionNodeEvent");
}

TEST(OntologyTest, DefaultNamespacesAgreeAcrossFilesAndTheReadme) {
  Graph prefixes;
  prefixes.parseFile(ontologyDir() / "prefixes.ttl");
  std::map<std::string, std::string> declared;
  for (const Triple& t : prefixes.triples()) {
    if (t.p.value != kSh + "prefix") continue;
    for (const Triple& u : prefixes.triples()) {
      if (u.s == t.s && u.p.value == kSh + "namespace") declared[t.o.value] = u.o.value;
    }
  }
  EXPECT_EQ(declared["kgs"], kKgs);
  EXPECT_EQ(declared["kgr"], kKgr);
  EXPECT_EQ(declared["revt"], kRevt);
  EXPECT_EQ(declared["sem"], kSem);
  EXPECT_EQ(declared["dbr"], "http://dbpedia.org/resource/");
  EXPECT_EQ(declared["dbc"], "http://dbpedia.org/resource/Category:");

  std::ifstream in(ontologyDir() / "README.md");
  std::stringstream readme;
  readme << in.rdbuf();
  for (const std::string& ns : {kKgs, kKgr, kRevt, kSem}) {
    EXPECT_NE(readme.str().find(ns), std::string::npos) << "README.md does not document " << ns;
  }
  // The schema itself uses the same defaults.
  EXPECT_EQ(classes(schema()).count(kKgs + "Task"), 1u);
}

TEST(OntologyTest, TheReadmeExamplesParseAndUseOnlyDeclaredTerms) {
  std::ifstream in(ontologyDir() / "README.md");
  std::stringstream readme;
  readme << in.rdbuf();
  const std::string text = readme.str();
  const std::string prefixes =
      "@prefix kgs: <" + kKgs + "> . @prefix kgr: <" + kKgr + "> . @prefix revt: <" + kRevt +
      "> . @prefix sem: <" + kSem + "> . @prefix rdfs: <" + kRdfs + "> . @prefix owl: <" + kOwl +
      "> . @prefix xsd: <" + kXsd + "> . @prefix dbr: <http://dbpedia.org/resource/> .\n";
  const Graph& g = schema();
  std::set<std::string> declared = classes(g);
  for (const std::string& p : properties(g)) declared.insert(p);
  for (const std::string& i : g.subjectsOfType(kOwl + "NamedIndividual")) declared.insert(i);
  int blocks = 0;
  for (std::size_t at = text.find("```turtle\n"); at != std::string::npos;
       at = text.find("```turtle\n", at + 1)) {
    const std::size_t begin = at + 10;
    const std::size_t end = text.find("```", begin);
    ASSERT_NE(end, std::string::npos);
    Graph example;
    example.parseString(prefixes + text.substr(begin, end - begin));
    ++blocks;
    for (const Triple& t : example.triples()) {
      for (const Term* term : {&t.p, &t.o}) {
        if (term->isIri() && (startsWith(term->value, kKgs) || startsWith(term->value, kSem) ||
                              (term == &t.o && t.p.value == kType))) {
          EXPECT_EQ(declared.count(term->value), 1u) << "README example uses " << term->value;
        }
      }
    }
  }
  EXPECT_EQ(blocks, 3);
}

}  // namespace
}  // namespace rkg::executor::bt::test
