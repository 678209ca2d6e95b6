// SPDX-License-Identifier: MIT
// JSON task submissions, parsed with nlohmann-json into task descriptions.
#include "executor/task/json_task.h"

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>

#include "storage/iri.h"

namespace rkg::executor::task {

using nlohmann::json;

namespace {

bool isNodeName(std::string_view s) {
  if (s.empty() || s.size() > 200) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      return false;
  return true;
}

bool isParamName(std::string_view s) {
  if (s.empty() || s.size() > 100) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

class Reader {
 public:
  Reader(const Vocabulary& v, const bt::NodeRegistry& registry)
      : vocab_(v), registry_(registry), limits_(registry.limits()) {}

  std::string name(const json& j, const std::string& path) const {
    if (!j.is_string() || j.get<std::string>().empty())
      throw TaskGraphError(path, "must be a non-empty string");
    const std::string s = j.get<std::string>();
    if (storage::isAbsoluteIri(s)) return s;
    if (s.find_first_of(" <>\"{}|^`\\") != std::string::npos ||
        std::any_of(s.begin(), s.end(),
                    [](char c) { return static_cast<unsigned char>(c) < 0x21; }))
      throw TaskGraphError(path, "\"" + s + "\" is not a valid name");
    return vocab_.kgr(s);
  }

  std::string scalar(const json& j, const std::string& path) const {
    if (j.is_string()) return j.get<std::string>();
    if (j.is_boolean()) return j.get<bool>() ? "true" : "false";
    if (j.is_number()) return j.dump();
    throw TaskGraphError(path, "must be a string, number or boolean");
  }

  /// A declared Integer, Number or Boolean parameter must be given as that JSON type (a string
  /// "10" is not a number); String parameters take any scalar.
  void checkJsonType(const bt::NodeType* type, const std::string& key, const json& value,
                     const std::string& path) const {
    const bt::ParamSpec* param = type != nullptr ? type->parameter(key) : nullptr;
    if (param == nullptr) return;
    bool ok = true;
    switch (param->type) {
      case bt::ParamType::String:
        return;
      case bt::ParamType::Integer:
        ok = value.is_number_integer();
        break;
      case bt::ParamType::Number:
        ok = value.is_number();
        break;
      case bt::ParamType::Boolean:
        ok = value.is_boolean();
        break;
    }
    if (!ok)
      throw TaskGraphError(path, "must be " + std::string(bt::toString(param->type)) +
                                     " (parameter " + key + " of " + type->name + "), not " +
                                     value.type_name() + " " + value.dump());
  }

  bt::NodeSpec node(const json& j, const std::string& path, std::size_t depth) {
    if (depth > limits_.maxDepth) throw TaskGraphError(path, bt::depthLimitMessage(limits_));
    if (++nodes_ > limits_.maxNodes) throw TaskGraphError(path, bt::nodeLimitMessage(limits_));
    if (!j.is_object()) throw TaskGraphError(path, "a tree node must be an object");
    for (const auto& [key, value] : j.items()) {
      (void)value;
      if (key != "type" && key != "name" && key != "params" && key != "children")
        throw TaskGraphError(path, "unknown key \"" + key + "\"");
    }
    bt::NodeSpec spec;
    if (!j.contains("type") || !j["type"].is_string() || j["type"].get<std::string>().empty())
      throw TaskGraphError(path, "needs a \"type\" string");
    spec.type = j["type"].get<std::string>();
    const bt::NodeType* type = registry_.find(spec.type);
    if (j.contains("name")) {
      // The name becomes the local name of the node's IRI (revt:<task>_<name>), so it must
      // be one that reads back as itself.
      if (!j["name"].is_string() || !isNodeName(j["name"].get<std::string>()))
        throw TaskGraphError(
            path + ".name",
            "must be a name of letters, digits, '_', '-' and '.', not " + j["name"].dump());
      spec.name = j["name"].get<std::string>();
    }
    if (j.contains("params")) {
      const json& params = j["params"];
      if (!params.is_object()) throw TaskGraphError(path + ".params", "must be an object");
      for (const auto& [key, value] : params.items()) {
        const std::string p = path + ".params." + key;
        // The key names an RDF resource (<node>_p_<key>) unless it is a property of its own.
        if (!isParamName(key))
          throw TaskGraphError(p, "a parameter name is letters, digits and '_'");
        if ((key == "targets" || key == "features") && !value.is_array())
          throw TaskGraphError(p, key == "targets" ? "must be an array of object names"
                                                   : "must be an array of {\"u\", \"v\", \"of\"}");
        if (key == "targets" && value.is_array()) {
          std::vector<std::string> iris;
          for (std::size_t i = 0; i < value.size(); ++i)
            iris.push_back(name(value[i], p + "[" + std::to_string(i) + "]"));
          std::sort(iris.begin(), iris.end());
          std::string joined;
          for (const auto& s : iris) joined += (joined.empty() ? "" : " ") + s;
          spec.params.set(key, joined);
        } else if (key == "features" && value.is_array()) {
          std::string joined;
          for (std::size_t i = 0; i < value.size(); ++i) {
            const json& f = value[i];
            const std::string fp = p + "[" + std::to_string(i) + "]";
            if (!f.is_object() || !f.contains("u") || !f.contains("v") || !f["u"].is_number() ||
                !f["v"].is_number())
              throw TaskGraphError(fp, "a feature is {\"u\": number, \"v\": number, \"of\": name}");
            std::string enc = f["u"].dump() + " " + f["v"].dump();
            if (f.contains("of")) enc += " " + name(f["of"], fp + ".of");
            joined += (joined.empty() ? "" : ";") + enc;
          }
          spec.params.set(key, joined);
        } else {
          checkJsonType(type, key, value, p);
          spec.params.set(key, scalar(value, p));
        }
      }
    }
    if (j.contains("children")) {
      const json& children = j["children"];
      if (!children.is_array()) throw TaskGraphError(path + ".children", "must be an array");
      for (std::size_t i = 0; i < children.size(); ++i)
        spec.children.push_back(
            node(children[i], path + ".children[" + std::to_string(i) + "]", depth + 1));
    }
    return spec;
  }

 private:
  const Vocabulary& vocab_;
  const bt::NodeRegistry& registry_;
  const bt::TreeLimits& limits_;
  std::size_t nodes_ = 0;
};

/// Gives every unnamed node "<type>_<pre-order index>", as the registry would.
void nameNodes(bt::NodeSpec& spec, int& counter) {
  int id = counter++;
  if (spec.name.empty()) spec.name = spec.type + "_" + std::to_string(id);
  for (auto& c : spec.children) nameNodes(c, counter);
}

}  // namespace

std::string requestedJsonId(std::string_view text) {
  // Only the top level matters: deeper values are dropped as they are read (a deeply nested
  // document costs no memory here; parseJsonTask then refuses it).
  json j = json::parse(
      text, [](int depth, json::parse_event_t, json&) { return depth <= 1; }, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("id") || !j["id"].is_string()) return {};
  return j["id"].get<std::string>();
}

TaskDescription parseJsonTask(std::string_view text, const Vocabulary& vocab,
                              std::string_view assignedId, const bt::NodeRegistry* registry) {
  const TaskGraphCodec codec(vocab, registry);  // the registry, or the built-ins
  const bt::TreeLimits& limits = codec.registry().limits();
  // A tree level is two JSON levels (a node object, its "children" array), and a node's
  // "params" adds at most three; the document's own object and "tree" add two.
  const std::size_t maxNesting = 2 * limits.maxDepth + 5;
  json j;
  try {
    // The callback sees the nesting depth of every value as it is read: the parser stops at
    // the first one too deep, before it has built (or, later, recursed over) the rest.
    j = json::parse(text, [&](int depth, json::parse_event_t, json&) {
      if (static_cast<std::size_t>(depth) > maxNesting)
        throw TaskGraphError("$", "JSON nested deeper than " + std::to_string(maxNesting) +
                                      " levels: " + bt::depthLimitMessage(limits));
      return true;
    });
  } catch (const json::exception& e) {  // syntax, and numbers out of range (1e400)
    throw TaskGraphError("$", std::string("not JSON: ") + e.what());
  }
  if (!j.is_object()) throw TaskGraphError("$", "a task must be a JSON object");
  static const char* const kKeys[] = {"id",    "context",     "objects",     "actor",
                                      "place", "controlMode", "combination", "tickRate",
                                      "scene", "seed",        "tree"};
  for (const auto& [key, value] : j.items()) {
    (void)value;
    if (std::find(std::begin(kKeys), std::end(kKeys), key) == std::end(kKeys))
      throw TaskGraphError("$", "unknown key \"" + key + "\"");
  }
  Reader r(vocab, codec.registry());
  TaskDescription task;
  const std::string id(assignedId);
  task.iri = vocab.taskIri(id);
  if (j.contains("context")) {
    const json& c = j["context"];
    if (c.is_string()) {
      task.contextIri = vocab.kgr("ctx_" + id);
      task.contextLabel = c.get<std::string>();
    } else if (c.is_object()) {
      task.contextIri =
          c.contains("iri") ? r.name(c["iri"], "$.context.iri") : vocab.kgr("ctx_" + id);
      if (c.contains("label")) task.contextLabel = r.scalar(c["label"], "$.context.label");
    } else {
      throw TaskGraphError("$.context", "must be a string or {\"iri\", \"label\"}");
    }
  }
  if (j.contains("objects")) {
    const json& objs = j["objects"];
    if (!objs.is_array()) throw TaskGraphError("$.objects", "must be an array");
    for (std::size_t i = 0; i < objs.size(); ++i) {
      const std::string p = "$.objects[" + std::to_string(i) + "]";
      const json& o = objs[i];
      TaskObject obj;
      if (o.is_string()) {
        obj.iri = r.name(o, p);
      } else if (o.is_object() && o.contains("name")) {
        obj.iri = r.name(o["name"], p + ".name");
        if (o.contains("label")) obj.label = r.scalar(o["label"], p + ".label");
        if (o.contains("dbpedia")) {
          const json& d = o["dbpedia"];
          if (!d.is_string() || d.get<std::string>().empty())
            throw TaskGraphError(p + ".dbpedia", "must be a DBpedia resource name or IRI");
          const std::string s = d.get<std::string>();
          obj.sameAs.push_back(storage::isAbsoluteIri(s) ? s : std::string(kDbr) + s);
        }
      } else {
        throw TaskGraphError(p, "an object is a name or {\"name\", \"dbpedia\", \"label\"}");
      }
      task.objects.push_back(std::move(obj));
    }
    std::sort(task.objects.begin(), task.objects.end(),
              [](const TaskObject& a, const TaskObject& b) { return a.iri < b.iri; });
  }
  if (j.contains("actor")) task.actor = r.name(j["actor"], "$.actor");
  if (j.contains("place")) task.place = r.name(j["place"], "$.place");
  if (j.contains("controlMode")) {
    const std::string m = r.scalar(j["controlMode"], "$.controlMode");
    if (m == "velocity")
      task.controlMode = vocab.kgs("VelocityControl");
    else if (m == "waypoint")
      task.controlMode = vocab.kgs("WaypointControl");
    else
      throw TaskGraphError("$.controlMode", "must be \"velocity\" or \"waypoint\"");
  }
  if (j.contains("combination")) {
    const std::string m = r.scalar(j["combination"], "$.combination");
    if (m == "parallel")
      task.combination = vocab.kgs("ParallelCombination");
    else if (m == "sequential")
      task.combination = vocab.kgs("SequentialCombination");
    else
      throw TaskGraphError("$.combination", "must be \"parallel\" or \"sequential\"");
  }
  if (j.contains("tickRate")) {
    const json& rate = j["tickRate"];
    if (!rate.is_number() || !(rate.get<double>() > 0) || rate.get<double>() > 100000)
      throw TaskGraphError("$.tickRate", "must be a rate in (0, 1e5] Hz");
    task.tickRate = rate.get<double>();
  }
  if (j.contains("scene")) {
    if (!j["scene"].is_string() || !isSceneName(j["scene"].get<std::string>()))
      throw TaskGraphError("$.scene",
                           "must be the plain name of a file of the scenes folder "
                           "([A-Za-z0-9_.-], no path), not " +
                               j["scene"].dump());
    task.scene = j["scene"].get<std::string>();
  }
  if (j.contains("seed")) {
    const json& seed = j["seed"];
    if (!seed.is_number_unsigned() || seed.get<std::uint64_t>() > 0xffffffffu)
      throw TaskGraphError("$.seed", "must be a non-negative integer");
    task.sceneSeed = seed.get<unsigned>();
  }
  if (j.contains("tree")) {
    bt::NodeSpec tree = r.node(j["tree"], "$.tree", 1);
    int counter = 0;
    nameNodes(tree, counter);
    task.tree = std::move(tree);
  }
  return task;
}

}  // namespace rkg::executor::task
