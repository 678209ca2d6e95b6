// SPDX-License-Identifier: MIT
// The specify hook: context -> Specification -> task description fields.
#include "executor/specify/hook.h"

#include <nlohmann/json.hpp>

namespace rkg::executor::specify {

bool applySpecification(const Specification& spec, task::TaskDescription& task) {
  if (!spec.found || !spec.tree) return false;
  task.tree = spec.tree;
  if (task.combination.empty()) task.combination = spec.combination;
  if (task.controlMode.empty()) task.controlMode = spec.controlMode;
  if (task.objects.empty()) task.objects = spec.objects;
  return true;
}

std::function<void(const task::TaskDescription&, const Specification&, const task::TripleSet&)>
explanationWriter(storage::QuadStore& store, task::Vocabulary vocabulary) {
  return
      [&store, vocabulary = std::move(vocabulary)](
          const task::TaskDescription& task, const Specification&, const task::TripleSet& triples) {
        auto txn = store.write();
        const storage::TermId g = txn.intern(storage::Term::iri(vocabulary.taskGraph(task.id())));
        for (const task::Triple& t : triples.triples())
          txn.insert({txn.intern(t.s), txn.intern(t.p), txn.intern(t.o), g});
        txn.commit();
      };
}

SubmitResult specifyOnSubmit(const Specifier& specifier, task::TaskDescription& task,
                             const storage::Snapshot& snapshot, const HookOptions& options) {
  SpecifyRequest request;
  request.context = task.contextLabel;
  request.method = options.method;
  request.taskIri = task.iri;
  if (options.firstFrame) request.image = options.firstFrame(task);
  const Specification spec = specifier.specify(snapshot, request);
  SubmitResult out;
  out.json = toJson(spec).dump();
  out.found = applySpecification(spec, task);
  if (out.found) {
    out.triples = specifier.explanationTriples(spec, task.iri);
  } else {
    out.reason = "no successful experience in the knowledge base fits it (method " +
                 std::string(methodName(spec.method)) + ", decided by " +
                 (spec.path.empty() ? std::string("none") : spec.path) + ")";
    for (const std::string& n : spec.notes) out.reason += "; " + n;
  }
  return out;
}

namespace {

/// WordNet's nouns into their graph, at the first use of a store (about 0.5 M quads).
std::size_t ensureLexicon(storage::QuadStore& store, const SpecifierConfig& config) {
  const std::string graph =
      config.wordnetGraph.empty() ? config.namespaces.graphs + "wordnet" : config.wordnetGraph;
  return ensureWordNet(store, defaultWordNetDir(), graph).quads;
}

}  // namespace

std::size_t ensureKnowledgeBase(storage::QuadStore& store, const std::string& kbDir,
                                const SpecifierConfig& config) {
  const task::Vocabulary v(config.namespaces);
  const std::string taxonomy =
      config.taxonomyGraph.empty() ? config.namespaces.graphs + "taxonomy" : config.taxonomyGraph;
  const std::string prefix =
      config.knowledgePrefix.empty() ? v.knowledgePrefix() : config.knowledgePrefix;
  {
    const storage::Snapshot snap = store.read();
    bool hasTaxonomy = false, hasExperience = false;
    for (const storage::TermId g : snap.namedGraphs()) {
      const std::string iri = snap.decode(g).value;
      hasTaxonomy = hasTaxonomy || iri == taxonomy;
      hasExperience = hasExperience || iri.starts_with(prefix);
    }
    if (hasTaxonomy && hasExperience) return ensureLexicon(store, config);
  }
  const std::size_t n = loadKnowledgeBase(store, kbDir, config);
  return n + ensureLexicon(store, config);
}

TaskSpecifyHook makeSpecifyHook(std::shared_ptr<const Specifier> specifier, HookOptions options) {
  return [specifier = std::move(specifier), options = std::move(options)](
             task::TaskDescription& task, const storage::Snapshot& snapshot) {
    if (task.tree || task.contextLabel.empty()) return;
    SpecifyRequest request;
    request.context = task.contextLabel;
    request.method = options.method;
    request.taskIri = task.iri;
    if (options.firstFrame) request.image = options.firstFrame(task);
    const Specification spec = specifier->specify(snapshot, request);
    if (!applySpecification(spec, task)) return;
    if (options.onSpecified)
      options.onSpecified(task, spec, specifier->explanationTriples(spec, task.iri));
  };
}

}  // namespace rkg::executor::specify
