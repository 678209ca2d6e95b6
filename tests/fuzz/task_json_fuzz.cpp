// SPDX-License-Identifier: MIT
// libFuzzer target: JSON task submissions through the path POST /tasks takes up to the store
// (TaskService::submitJson): the requested id, task::parseJsonTask with the registry (types of
// declared parameters, tree limits), the registry's build (every node type, parameter value and
// range, names), and the task graph written as RDF. Oracles besides the sanitizers: an
// accepted task's graph must read back (TaskGraphCodec::fromRdf) to the same tree, and every
// refusal must be a TaskGraphError or a bt::BuildError, never another exception.
#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "executor/bt/errors.h"
#include "executor/bt/registry.h"
#include "executor/task/json_task.h"
#include "executor/task/task_graph.h"

namespace {

using namespace rkg::executor;

/// The built-ins and an action with declared parameters of every type, as a robot registers.
const bt::NodeRegistry& registry() {
  static const bt::NodeRegistry r = [] {
    bt::NodeRegistry out = bt::NodeRegistry::withBuiltins();
    out.addStatefulAction(
        "Servo",
        [](const bt::NodeSpec&) -> std::unique_ptr<bt::StatefulAction> {
          struct Idle final : bt::StatefulAction {
            bt::Status onStart(bt::TickContext&) override { return bt::Status::Success; }
            bt::Status onRunning(bt::TickContext&) override { return bt::Status::Success; }
            void onHalted(bt::TickContext&) override {}
          };
          return std::make_unique<Idle>();
        },
        bt::NodeManifest{
            "",
            std::vector<bt::ParamSpec>{{"constraint"},
                                       {"targets"},
                                       {"features"},
                                       {"tolerance", bt::ParamType::Number, false, 0.0, 1000.0},
                                       {"steps", bt::ParamType::Integer, false, 1.0, 100.0},
                                       {"fast", bt::ParamType::Boolean}},
            "a servo"});
    return out;
  }();
  return r;
}

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "task_json_fuzz: %s: %s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const task::Vocabulary vocab;
  const task::TaskGraphCodec codec(vocab, &registry());
  std::string id = task::requestedJsonId(text);
  // The service refuses other ids before parsing (TaskService::submitJson's validId).
  if (id.size() > 128 || !std::all_of(id.begin(), id.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
      }))
    return 0;
  if (id.empty()) id = "task_1";
  task::TaskDescription description;
  try {
    description = task::parseJsonTask(text, vocab, id, &registry());
    description.state = vocab.state(task::TaskState::Queued);
  } catch (const task::TaskGraphError&) {
    return 0;  // refused: the service answers 400
  } catch (const std::exception& e) {
    fail("parseJsonTask threw something other than TaskGraphError", e.what());
  }
  if (description.tree) {
    try {
      (void)registry().build(*description.tree);
    } catch (const bt::BuildError&) {
      return 0;  // refused: 400
    } catch (const std::exception& e) {
      fail("build threw something other than BuildError", e.what());
    }
  }
  task::TripleSet rdf;
  try {
    rdf = codec.toRdf(description);
  } catch (const task::TaskGraphError&) {
    return 0;  // e.g. an id that is no IRI local name: refused (400)
  } catch (const std::exception& e) {
    fail("toRdf threw something other than TaskGraphError", e.what());
  }
  // What the executor reads back after a restart must be the same task.
  task::TaskDescription back;
  try {
    back = codec.fromRdf(rdf);
  } catch (const std::exception& e) {
    fail("an accepted task graph does not read back", e.what());
  }
  if (back.tree.has_value() != description.tree.has_value() ||
      (back.tree && bt::toString(*back.tree) != bt::toString(*description.tree)))
    fail("the tree read back differs",
         (back.tree ? bt::toString(*back.tree) : "none") + " vs " +
             (description.tree ? bt::toString(*description.tree) : "none"));
  return 0;
}
