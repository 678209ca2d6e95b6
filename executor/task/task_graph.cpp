// SPDX-License-Identifier: MIT
// Task descriptions to triples and back, with errors that name the offending node.
#include "executor/task/task_graph.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <set>
#include <sstream>

namespace rkg::executor::task {

using storage::Term;

std::string_view localName(std::string_view iri) {
  auto cut = iri.find_last_of("#/");
  return cut == std::string_view::npos ? iri : iri.substr(cut + 1);
}

std::string TaskDescription::id() const { return std::string(localName(iri)); }

namespace {

struct BuiltinParam {
  const char* name;
  const char* datatype;
};
constexpr BuiltinParam kBuiltinParams[] = {
    {"successThreshold", "integer"}, {"failureThreshold", "integer"}, {"numAttempts", "integer"},
    {"numCycles", "integer"},        {"timeoutMs", "decimal"},        {"tolerance", "double"},
};

struct ConstraintClass {
  const char* code;
  const char* cls;
};
constexpr ConstraintClass kConstraintClasses[] = {
    {"p2p", "P2PConstraintEvent"},
    {"p2l", "P2LConstraintEvent"},
    {"l2l", "L2LConstraintEvent"},
    {"par", "ParConstraintEvent"},
};
/// The engine type a constraint node gets when its graph names none and the registry has no
/// type of class kgs:GeometricConstraintEvent (the robot's, executor/robot, is not registered).
constexpr const char* kDefaultConstraintType = "ServoConstraint";

std::string formatDouble(double v) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  (void)ec;
  std::string s(buf, end);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::vector<std::string> split(std::string_view s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

std::vector<std::string> words(std::string_view s) {
  std::istringstream in{std::string(s)};
  std::vector<std::string> out;
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

bool isNumber(const std::string& s) {
  if (s.empty()) return false;
  double v = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc{} && end == s.data() + s.size();
}

bool isInteger(const std::string& s) {
  long long v = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return !s.empty() && ec == std::errc{} && end == s.data() + s.size();
}

}  // namespace

std::string TaskGraphCodec::nodeIri(const TaskDescription& task, const std::string& name) const {
  auto it = task.nodeIris.find(name);
  if (it != task.nodeIris.end()) return it->second;
  return vocab_.revt(task.id() + "_" + name);
}

bool isSceneName(std::string_view name) {
  if (name.empty() || name.size() > 255 || name.front() == '.') return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      return false;
  return true;
}

const bt::NodeRegistry& TaskGraphCodec::registry() const {
  static const bt::NodeRegistry builtins = bt::NodeRegistry::withBuiltins();
  return registry_ != nullptr ? *registry_ : builtins;
}

std::string TaskGraphCodec::nodeClass(const bt::NodeSpec& node) const {
  if (const std::string* c = node.params.find("constraint")) {
    for (const auto& cc : kConstraintClasses)
      if (*c == cc.code) return vocab_.kgs(cc.cls);
  }
  if (const bt::NodeType* t = registry().find(node.type)) return vocab_.kgs(t->rdfClass);
  return vocab_.kgs(bt::genericClass(bt::NodeKind::Action));
}

// ------------------------------------------------------------------ writing

TripleSet TaskGraphCodec::toRdf(const TaskDescription& task) const {
  if (task.iri.empty()) throw TaskGraphError("task", "has no IRI");
  const std::string type = Vocabulary::rdf("type");
  const std::string label = Vocabulary::rdfs("label");
  TripleSet out;
  const std::string& t = task.iri;
  out.addIri(t, type, vocab_.kgs("Task"));
  if (!task.contextIri.empty()) {
    out.addIri(t, vocab_.kgs("hasContext"), task.contextIri);
    out.addIri(task.contextIri, type, vocab_.kgs("Context"));
    if (!task.contextLabel.empty()) out.addLiteral(task.contextIri, label, task.contextLabel);
  }
  for (const TaskObject& o : task.objects) {
    out.addIri(t, vocab_.kgs("usesObject"), o.iri);
    if (!task.contextIri.empty()) out.addIri(task.contextIri, vocab_.kgs("mentionsObject"), o.iri);
    out.addIri(o.iri, type, vocab_.kgs("Object"));
    if (!o.label.empty()) out.addLiteral(o.iri, label, o.label);
    for (const std::string& same : o.sameAs) out.addIri(o.iri, Vocabulary::owl("sameAs"), same);
  }
  if (!task.actor.empty()) {
    out.addIri(t, Vocabulary::sem("hasActor"), task.actor);
    out.addIri(task.actor, type, Vocabulary::sem("Actor"));
  }
  if (!task.place.empty()) {
    out.addIri(t, Vocabulary::sem("hasPlace"), task.place);
    out.addIri(task.place, type, Vocabulary::sem("Place"));
  }
  if (!task.controlMode.empty()) out.addIri(t, vocab_.kgs("hasControlMode"), task.controlMode);
  if (!task.combination.empty()) out.addIri(t, vocab_.kgs("hasCombination"), task.combination);
  out.addLiteral(t, vocab_.kgs("tickRate"), formatDouble(task.tickRate), Vocabulary::xsd("double"));
  if (!task.state.empty()) out.addIri(t, vocab_.kgs("hasTaskState"), task.state);
  if (!task.scene.empty()) {
    const std::string frame = t + "_frame0";
    out.addIri(t, vocab_.kb("initialFrame"), frame);
    out.addIri(frame, type, vocab_.kb("CameraFrame"));
    out.addLiteral(frame, vocab_.kb("sceneFile"), task.scene);
    out.addLiteral(frame, vocab_.kb("sceneSeed"), std::to_string(task.sceneSeed),
                   Vocabulary::xsd("integer"));
  }
  if (!task.tree) return out;
  try {
    bt::checkLimits(*task.tree, registry().limits());  // writeNode recurses once per level
  } catch (const bt::TreeLimitExceeded& e) {
    throw TaskGraphError(t, e.what());
  }

  std::set<std::string> seen;
  auto writeNode = [&](auto& self, const bt::NodeSpec& node, int childIndex,
                       const std::string& parentIri) -> void {
    if (node.name.empty())
      throw TaskGraphError(parentIri.empty() ? t : parentIri,
                           "a node of type \"" + node.type + "\" has no name");
    const std::string n = nodeIri(task, node.name);
    if (!seen.insert(n).second) throw TaskGraphError(n, "appears twice in the tree");
    if (parentIri.empty()) {
      out.addIri(t, vocab_.kgs("hasRootNode"), n);
    } else {
      out.addIri(parentIri, vocab_.kgs("hasChild"), n);
      out.addLiteral(n, vocab_.kgs("childIndex"), std::to_string(childIndex),
                     Vocabulary::xsd("integer"));
    }
    out.addIri(n, type, nodeClass(node));
    out.addLiteral(n, vocab_.kgs("nodeType"), node.type);
    for (const auto& [name, value] : node.params.entries()) {
      if (name == "constraint") {  // the class says it, so it must be one with a class
        bool known = false;
        for (const auto& cc : kConstraintClasses) known = known || value == cc.code;
        if (!known)
          throw TaskGraphError(
              n, "parameter constraint: \"" + value + "\" is not p2p, p2l, l2l or par");
        continue;
      }
      if (name == "targets") {
        for (const std::string& target : words(value))
          out.addIri(n, vocab_.kgs("hasTarget"), target);
        continue;
      }
      if (name == "features") {
        int index = 0;
        for (const std::string& f : split(value, ';')) {
          auto w = words(f);
          if (w.empty()) continue;
          if (w.size() < 2 || w.size() > 3 || !isNumber(w[0]) || !isNumber(w[1]))
            throw TaskGraphError(
                n, "parameter features: \"" + f + "\" is not \"u v [featureOf-IRI]\"");
          const std::string fi = n + "_f" + std::to_string(++index);
          out.addIri(n, vocab_.kgs("hasFeature"), fi);
          out.addIri(fi, type, vocab_.kgs("ImagePoint"));
          out.addLiteral(fi, vocab_.kgs("featureIndex"), std::to_string(index),
                         Vocabulary::xsd("integer"));
          out.addLiteral(fi, vocab_.kgs("u"), w[0], Vocabulary::xsd("double"));
          out.addLiteral(fi, vocab_.kgs("v"), w[1], Vocabulary::xsd("double"));
          if (w.size() == 3) out.addIri(fi, vocab_.kgs("featureOf"), w[2]);
        }
        continue;
      }
      bool builtin = false;
      for (const auto& bp : kBuiltinParams) {
        if (name == bp.name) {
          // Written as a typed literal, so it must be one (fromRdf checks the same).
          if (std::string_view(bp.datatype) == "integer" ? !isInteger(value) : !isNumber(value))
            throw TaskGraphError(
                n, "parameter " + name + ": \"" + value + "\" is not " +
                       (std::string_view(bp.datatype) == "integer" ? "an integer" : "a number"));
          out.addLiteral(n, vocab_.kgs(bp.name), value, Vocabulary::xsd(bp.datatype));
          builtin = true;
        }
      }
      if (builtin) continue;
      const std::string pi = n + "_p_" + name;
      out.addIri(n, vocab_.kgs("hasParameter"), pi);
      out.addIri(pi, type, vocab_.kgs("Parameter"));
      out.addLiteral(pi, vocab_.kgs("parameterName"), name);
      out.addLiteral(pi, vocab_.kgs("parameterValue"), value);
    }
    for (std::size_t i = 0; i < node.children.size(); ++i)
      self(self, node.children[i], static_cast<int>(i), n);
  };
  writeNode(writeNode, *task.tree, 0, "");
  return out;
}

// ------------------------------------------------------------------ reading

TaskDescription TaskGraphCodec::fromRdf(const TripleSet& graph) const {
  const Term typeP = Term::iri(Vocabulary::rdf("type"));
  const std::string type = typeP.value;
  const std::string label = Vocabulary::rdfs("label");
  auto tasks = graph.subjects(type, Term::iri(vocab_.kgs("Task")));
  if (tasks.empty()) throw TaskGraphError("graph", "holds no kgs:Task");
  if (tasks.size() > 1)
    throw TaskGraphError(tasks[1]->value, "is a second kgs:Task (a task graph holds one)");
  const Term& t = *tasks.front();
  if (!t.isIri()) throw TaskGraphError("_:" + t.value, "a task must be named by an IRI");

  auto iriOf = [&](const Term* term, const Term& subject, std::string_view what) {
    if (term == nullptr) return std::string();
    if (!term->isIri())
      throw TaskGraphError(subject.value,
                           std::string(what) + " must be an IRI, not \"" + term->value + "\"");
    return term->value;
  };
  auto literalOf = [&](const Term* term, const Term& subject, std::string_view what) {
    if (term == nullptr) return std::string();
    if (!term->isLiteral())
      throw TaskGraphError(subject.value, std::string(what) + " must be a literal");
    return term->value;
  };

  TaskDescription task;
  task.iri = t.value;
  if (const Term* ctx = graph.object(t, vocab_.kgs("hasContext"))) {
    task.contextIri = iriOf(ctx, t, "kgs:hasContext");
    task.contextLabel = literalOf(graph.object(*ctx, label), *ctx, "rdfs:label");
  }
  std::set<std::string> objectIris;
  for (const Term* o : graph.objects(t, vocab_.kgs("usesObject")))
    objectIris.insert(iriOf(o, t, "kgs:usesObject"));
  for (const Term* o : graph.subjects(type, Term::iri(vocab_.kgs("Object"))))
    if (o->isIri()) objectIris.insert(o->value);
  for (const std::string& iri : objectIris) {
    TaskObject obj;
    obj.iri = iri;
    Term o = Term::iri(iri);
    obj.label = literalOf(graph.object(o, label), o, "rdfs:label");
    for (const Term* same : graph.objects(o, Vocabulary::owl("sameAs")))
      obj.sameAs.push_back(iriOf(same, o, "owl:sameAs"));
    std::sort(obj.sameAs.begin(), obj.sameAs.end());
    task.objects.push_back(std::move(obj));
  }
  task.actor = iriOf(graph.object(t, Vocabulary::sem("hasActor")), t, "sem:hasActor");
  task.place = iriOf(graph.object(t, Vocabulary::sem("hasPlace")), t, "sem:hasPlace");
  task.controlMode = iriOf(graph.object(t, vocab_.kgs("hasControlMode")), t, "kgs:hasControlMode");
  task.combination = iriOf(graph.object(t, vocab_.kgs("hasCombination")), t, "kgs:hasCombination");
  task.state = iriOf(graph.object(t, vocab_.kgs("hasTaskState")), t, "kgs:hasTaskState");
  if (const Term* rate = graph.object(t, vocab_.kgs("tickRate"))) {
    const std::string lex = literalOf(rate, t, "kgs:tickRate");
    double v = 0;
    auto [end, ec] = std::from_chars(lex.data(), lex.data() + lex.size(), v);
    if (ec != std::errc{} || end != lex.data() + lex.size() || !(v > 0) || v > 100000)
      throw TaskGraphError(t.value, "kgs:tickRate \"" + lex + "\" is not a rate in (0, 1e5] Hz");
    task.tickRate = v;
  }

  if (const Term* frame = graph.object(t, vocab_.kb("initialFrame"));
      frame && !frame->isLiteral()) {
    if (const Term* file = graph.object(*frame, vocab_.kb("sceneFile"))) {
      task.scene = literalOf(file, *frame, "kb:sceneFile");
      if (!isSceneName(task.scene))
        throw TaskGraphError(frame->value, "kb:sceneFile \"" + task.scene +
                                               "\" is not the name of a file of the scenes folder");
    }
    if (const Term* seed = graph.object(*frame, vocab_.kb("sceneSeed"))) {
      const std::string lex = literalOf(seed, *frame, "kb:sceneSeed");
      unsigned v = 0;
      auto [end, ec] = std::from_chars(lex.data(), lex.data() + lex.size(), v);
      if (ec != std::errc{} || end != lex.data() + lex.size())
        throw TaskGraphError(frame->value, "kb:sceneSeed \"" + lex + "\" is not a seed");
      task.sceneSeed = v;
    }
  }

  const Term* root = graph.object(t, vocab_.kgs("hasRootNode"));
  if (root == nullptr) return task;  // to be specified from the knowledge base
  iriOf(root, t, "kgs:hasRootNode");

  const std::string taskPrefix = task.id() + "_";
  const bt::TreeLimits& limits = registry().limits();
  // Parents per node, counted in one pass (a look-up per node would be quadratic).
  std::map<std::string, std::size_t, std::less<>> parents;
  const std::string hasChild = vocab_.kgs("hasChild");
  for (const Triple& tr : graph.triples())
    if (tr.p.value == hasChild) ++parents[tr.o.value];
  std::set<std::string> onPath, visited, names;
  auto readNode = [&](auto& self, const Term& n, std::size_t depth) -> bt::NodeSpec {
    if (!n.isIri()) throw TaskGraphError("_:" + n.value, "tree nodes must be IRIs");
    if (depth > limits.maxDepth) throw TaskGraphError(n.value, bt::depthLimitMessage(limits));
    if (visited.size() >= limits.maxNodes)
      throw TaskGraphError(n.value, bt::nodeLimitMessage(limits));
    if (onPath.count(n.value)) throw TaskGraphError(n.value, "is its own ancestor (a cycle)");
    if (visited.count(n.value)) throw TaskGraphError(n.value, "is reached twice in the tree");
    if (auto p = parents.find(n.value); p != parents.end() && p->second > 1)
      throw TaskGraphError(n.value, "has more than one parent (kgs:hasChild)");
    onPath.insert(n.value);
    visited.insert(n.value);
    bt::NodeSpec spec;
    // Name: the local name, without a "<task id>_" prefix.
    std::string name(localName(n.value));
    if (name.size() > taskPrefix.size() && name.compare(0, taskPrefix.size(), taskPrefix) == 0)
      name = name.substr(taskPrefix.size());
    if (names.count(name)) name = std::string(localName(n.value));
    if (names.count(name)) name = n.value;
    names.insert(name);
    spec.name = name;
    task.nodeIris[name] = n.value;

    // Class and engine type.
    std::string cls;
    for (const Term* c : graph.objects(n, type)) {
      if (c->isIri() &&
          c->value.compare(0, vocab_.namespaces().kgs.size(), vocab_.namespaces().kgs) == 0) {
        if (!cls.empty() && cls != c->value)
          throw TaskGraphError(n.value,
                               "has two node-event classes <" + cls + "> and <" + c->value + ">");
        cls = c->value;
      }
    }
    const std::string clsLocal(localName(cls));
    std::string nodeType = literalOf(graph.object(n, vocab_.kgs("nodeType")), n, "kgs:nodeType");
    for (const auto& cc : kConstraintClasses) {
      if (clsLocal == cc.cls) {
        spec.params.set("constraint", cc.code);
        if (nodeType.empty()) {
          const bt::NodeType* servo = registry().typeOfClass("GeometricConstraintEvent");
          nodeType = servo != nullptr ? servo->name : kDefaultConstraintType;
        }
      }
    }
    if (nodeType.empty()) {
      if (const bt::NodeType* implied = registry().typeOfClass(clsLocal)) nodeType = implied->name;
    }
    if (nodeType.empty())
      throw TaskGraphError(
          n.value, cls.empty()
                       ? "has neither kgs:nodeType nor a kgs: node-event class"
                       : "has no kgs:nodeType and its class <" + cls + "> does not imply one");
    if (registry_ != nullptr && !registry_->contains(nodeType))
      throw TaskGraphError(n.value, "unknown node type \"" + nodeType + "\"");
    spec.type = nodeType;

    // Parameters.
    for (const auto& bp : kBuiltinParams) {
      if (const Term* v = graph.object(n, vocab_.kgs(bp.name))) {
        std::string lex = literalOf(v, n, std::string("kgs:") + bp.name);
        if (std::string_view(bp.datatype) == "integer" ? !isInteger(lex) : !isNumber(lex))
          throw TaskGraphError(n.value,
                               std::string("kgs:") + bp.name + " \"" + lex + "\" is not a number");
        spec.params.set(bp.name, lex);
      }
    }
    std::vector<std::string> targets;
    for (const Term* target : graph.objects(n, vocab_.kgs("hasTarget")))
      targets.push_back(iriOf(target, n, "kgs:hasTarget"));
    std::sort(targets.begin(), targets.end());
    if (!targets.empty()) {
      std::string joined;
      for (const std::string& s : targets) joined += (joined.empty() ? "" : " ") + s;
      spec.params.set("targets", joined);
    }
    std::map<long long, std::string> features;
    for (const Term* f : graph.objects(n, vocab_.kgs("hasFeature"))) {
      const std::string fname = f->isBlank() ? "_:" + f->value : f->value;
      std::string idx = literalOf(graph.object(*f, vocab_.kgs("featureIndex")), *f, "featureIndex");
      std::string u = literalOf(graph.object(*f, vocab_.kgs("u")), *f, "kgs:u");
      std::string v = literalOf(graph.object(*f, vocab_.kgs("v")), *f, "kgs:v");
      if (!isInteger(idx)) throw TaskGraphError(fname, "needs an integer kgs:featureIndex");
      if (!isNumber(u) || !isNumber(v))
        throw TaskGraphError(fname, "needs numeric kgs:u and kgs:v");
      std::string owner = iriOf(graph.object(*f, vocab_.kgs("featureOf")), *f, "kgs:featureOf");
      std::string enc = u + " " + v + (owner.empty() ? "" : " " + owner);
      if (!features.emplace(std::stoll(idx), enc).second)
        throw TaskGraphError(n.value, "has two features with kgs:featureIndex " + idx);
    }
    if (!features.empty()) {
      std::string joined;
      for (const auto& [i, enc] : features) joined += (joined.empty() ? "" : ";") + enc;
      spec.params.set("features", joined);
    }
    for (const Term* p : graph.objects(n, vocab_.kgs("hasParameter"))) {
      const std::string pname = p->isBlank() ? "_:" + p->value : p->value;
      std::string key = literalOf(graph.object(*p, vocab_.kgs("parameterName")), *p, "name");
      const Term* value = graph.object(*p, vocab_.kgs("parameterValue"));
      if (key.empty() || value == nullptr)
        throw TaskGraphError(pname,
                             "a kgs:Parameter needs kgs:parameterName and kgs:parameterValue");
      if (spec.params.has(key))
        throw TaskGraphError(n.value, "parameter \"" + key + "\" given twice");
      spec.params.set(key, literalOf(value, *p, "kgs:parameterValue"));
    }

    // Children in kgs:childIndex order.
    std::map<long long, const Term*> children;
    for (const Term* c : graph.objects(n, vocab_.kgs("hasChild"))) {
      iriOf(c, n, "kgs:hasChild");
      const Term* idx = graph.object(*c, vocab_.kgs("childIndex"));
      if (idx == nullptr) throw TaskGraphError(c->value, "is a child without kgs:childIndex");
      const std::string lex = literalOf(idx, *c, "kgs:childIndex");
      if (!isInteger(lex) || std::stoll(lex) < 0)
        throw TaskGraphError(c->value,
                             "kgs:childIndex \"" + lex + "\" is not a non-negative integer");
      auto [it, fresh] = children.emplace(std::stoll(lex), c);
      if (!fresh)
        throw TaskGraphError(n.value, "children <" + it->second->value + "> and <" + c->value +
                                          "> have the same kgs:childIndex " + lex);
    }
    for (const auto& [i, c] : children) spec.children.push_back(self(self, *c, depth + 1));
    onPath.erase(n.value);
    return spec;
  };
  task.tree = readNode(readNode, *root, 1);
  return task;
}

}  // namespace rkg::executor::task
