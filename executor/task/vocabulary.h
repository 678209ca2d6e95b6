// SPDX-License-Identifier: MIT
// The IRIs the task graphs and events use: the configurable kgs/kgr/revt namespaces, the fixed
// SEM/RDF/OWL/XSD ones, and the naming of task, history and knowledge-base graphs.
#pragma once

#include <string>
#include <string_view>

#include "executor/task/task_state.h"

namespace rkg::executor::task {

/// Fixed namespaces.
inline constexpr std::string_view kSem = "http://semanticweb.cs.vu.nl/2009/11/sem/";
inline constexpr std::string_view kRdf = "http://www.w3.org/1999/02/22-rdf-syntax-ns#";
inline constexpr std::string_view kRdfs = "http://www.w3.org/2000/01/rdf-schema#";
inline constexpr std::string_view kOwl = "http://www.w3.org/2002/07/owl#";
inline constexpr std::string_view kXsd = "http://www.w3.org/2001/XMLSchema#";
inline constexpr std::string_view kDbr = "http://dbpedia.org/resource/";

/// The configurable namespaces (ontology/README.md) and where task graphs live. The defaults
/// are the documented ones.
struct Namespaces {
  std::string kgs = "https://w3id.org/rkg/kgs#";
  std::string kgr = "https://w3id.org/rkg/kgr#";
  std::string revt = "https://w3id.org/rkg/revt#";
  /// Terms of the demonstration knowledge base (ontology/kb/README.md): kb:initialFrame, ...
  std::string kb = "https://w3id.org/rkg/kb#";
  /// Graph names: `<graphs>task/<id>` (the task graph), `<graphs>history/<id>` (its tick
  /// events), `<graphs>kb/<id>` (its abstracted experience, once it succeeded).
  std::string graphs = "https://w3id.org/rkg/graph/";
};

/// IRI builders over one set of namespaces.
class Vocabulary {
 public:
  Vocabulary() = default;
  explicit Vocabulary(Namespaces ns) : ns_(std::move(ns)) {}
  const Namespaces& namespaces() const { return ns_; }

  std::string kgs(std::string_view local) const { return ns_.kgs + std::string(local); }
  std::string kgr(std::string_view local) const { return ns_.kgr + std::string(local); }
  std::string revt(std::string_view local) const { return ns_.revt + std::string(local); }
  std::string kb(std::string_view local) const { return ns_.kb + std::string(local); }
  /// The IRI of a task state: kgs:Queued, kgs:Executing, ...
  std::string state(TaskState s) const { return kgs(toString(s)); }
  static std::string sem(std::string_view local) { return std::string(kSem) + std::string(local); }
  static std::string rdf(std::string_view local) { return std::string(kRdf) + std::string(local); }
  static std::string rdfs(std::string_view local) {
    return std::string(kRdfs) + std::string(local);
  }
  static std::string owl(std::string_view local) { return std::string(kOwl) + std::string(local); }
  static std::string xsd(std::string_view local) { return std::string(kXsd) + std::string(local); }

  /// The task id is the local name of the task IRI (`kgr:task_7` -> `task_7`).
  std::string taskIri(std::string_view id) const { return kgr(id); }
  std::string taskGraph(std::string_view id) const { return graph("task/", id); }
  std::string historyGraph(std::string_view id) const { return graph("history/", id); }
  std::string knowledgeGraph(std::string_view id) const { return graph("kb/", id); }
  /// The prefix shared by every knowledge-base graph.
  std::string knowledgePrefix() const { return ns_.graphs + "kb/"; }

 private:
  std::string graph(std::string_view kind, std::string_view id) const {
    return ns_.graphs + std::string(kind) + std::string(id);
  }
  Namespaces ns_;
};

/// The part of an IRI after its last '#' or '/' (the whole IRI if neither occurs).
std::string_view localName(std::string_view iri);

}  // namespace rkg::executor::task
