// SPDX-License-Identifier: MIT
// Adapter from the Specifier to the executor's specify hook (Executor::setSpecifier).
#pragma once

#include <functional>
#include <memory>

#include <opencv2/core.hpp>

#include "executor/specify/specifier.h"
#include "executor/task/task_graph.h"
#include "storage/quad_store.h"

namespace rkg::executor::specify {

/// The executor's hook type (executor::SpecifyHook, executor/executor.h).
using TaskSpecifyHook = std::function<void(task::TaskDescription&, const storage::Snapshot&)>;

/// What the hook does besides filling in the task.
struct HookOptions {
  Method method = Method::Combined;
  /// The first camera frame for a task (empty Mat: none).
  std::function<cv::Mat(const task::TaskDescription&)> firstFrame;
  /// Receives the result and its explanation triples. The hook cannot write them itself: the
  /// executor hands it a read snapshot and writes only codec_.toRdf(task).
  std::function<void(const task::TaskDescription&, const Specification&, const task::TripleSet&)>
      onSpecified;
};

/// A hook that, for a task with a context and no tree, sets the tree, the combination, the
/// control mode and (when the task names none) the objects from the knowledge base.
TaskSpecifyHook makeSpecifyHook(std::shared_ptr<const Specifier> specifier,
                                HookOptions options = {});

/// An `onSpecified` that writes the explanation triples into the task's graph
/// (`vocabulary.taskGraph(id)`) in its own write transaction. The executor calls the hook
/// holding only a read snapshot, so the write does not wait on it.
std::function<void(const task::TaskDescription&, const Specification&, const task::TripleSet&)>
explanationWriter(storage::QuadStore& store, task::Vocabulary vocabulary = {});

/// Applies `spec` to `task` (what the hook does); false when nothing was found.
bool applySpecification(const Specification& spec, task::TaskDescription& task);

/// A specification made when a task is submitted (TaskService's submit-time specifier).
struct SubmitResult {
  bool found = false;
  std::string reason;       ///< why nothing was found: the context, the method, the notes
  std::string json;         ///< toJson(spec) as text, for the REST reply
  task::TripleSet triples;  ///< explanationTriples(spec, task.iri), for the task graph
};

/// Specifies `task` (a context, no tree) from the knowledge base in `snapshot` and applies the
/// result to it; `options.method` and `options.firstFrame` as for the hook.
SubmitResult specifyOnSubmit(const Specifier& specifier, task::TaskDescription& task,
                             const storage::Snapshot& snapshot, const HookOptions& options = {});

/// Loads `kbDir` (ontology/kb) into `store` with loadKnowledgeBase unless its graphs are there
/// already (the taxonomy graph and at least one experience graph), and WordNet's nouns
/// (ensureWordNet, from defaultWordNetDir()) unless the WordNet graph is there. Returns the
/// quads loaded.
std::size_t ensureKnowledgeBase(storage::QuadStore& store, const std::string& kbDir,
                                const SpecifierConfig& config = {});

}  // namespace rkg::executor::specify
