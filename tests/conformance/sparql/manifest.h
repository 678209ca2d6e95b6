// SPDX-License-Identifier: MIT
// W3C test manifests (mf:Manifest in Turtle): reading, mf:include, and test entries, shared by
// the SPARQL syntax runner and the evaluation runners still to come.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "storage/term.h"

namespace rkg::conformance {

inline constexpr std::string_view kMf = "http://www.w3.org/2001/sw/DataAccess/tests/test-manifest#";
inline constexpr std::string_view kQt = "http://www.w3.org/2001/sw/DataAccess/tests/test-query#";
inline constexpr std::string_view kUt = "http://www.w3.org/2009/sparql/tests/test-update#";
inline constexpr std::string_view kDawgt = "http://www.w3.org/2001/sw/DataAccess/tests/test-dawg#";
inline constexpr std::string_view kRdfs = "http://www.w3.org/2000/01/rdf-schema#";

/// The triples of one manifest file, indexed by subject ("_:label" for blank nodes).
class ManifestGraph {
 public:
  /// Parses `file` (Turtle) with its own file: URL as base.
  explicit ManifestGraph(const std::filesystem::path& file);

  std::vector<storage::Term> objects(const storage::Term& subject,
                                     std::string_view predicate) const;
  std::optional<storage::Term> object(const storage::Term& subject,
                                      std::string_view predicate) const;
  /// The members of the RDF collection starting at `head`.
  std::vector<storage::Term> list(const storage::Term& head) const;
  /// The document node (the subject typed mf:Manifest, else the file URL).
  const storage::Term& documentNode() const { return document_; }

 private:
  static std::string key(const storage::Term& t);
  std::map<std::string, std::multimap<std::string, storage::Term>> bySubject_;
  storage::Term document_;
};

/// One test: a member of a manifest's mf:entries list.
struct TestEntry {
  storage::Term node;    // the test's IRI (or blank node)
  std::string type;      // full rdf:type IRI
  std::string name;      // mf:name
  std::string approval;  // dawgt:approval IRI, empty if none
  std::optional<storage::Term> action;
  std::optional<storage::Term> result;
  std::filesystem::path manifest;        // the manifest file it came from
  const ManifestGraph* graph = nullptr;  // to read further properties of action/result nodes
};

/// A manifest file with its tests (included manifests are separate entries of the set).
struct ManifestFile {
  std::filesystem::path path;
  std::string label;
  std::vector<TestEntry> tests;
};

/// Loads the manifest at `path` (a file, or a folder holding manifest.ttl) and every manifest
/// it reaches through mf:include, each file once, in include order.
class ManifestSet {
 public:
  explicit ManifestSet(const std::filesystem::path& path);
  const std::vector<ManifestFile>& files() const { return files_; }

 private:
  void load(const std::filesystem::path& file);
  std::vector<std::unique_ptr<ManifestGraph>> graphs_;
  std::vector<ManifestFile> files_;
  std::vector<std::filesystem::path> seen_;
};

/// "file:///abs/path" for a local path, and back.
std::string fileUrl(const std::filesystem::path& p);
std::filesystem::path urlToPath(std::string_view url);

}  // namespace rkg::conformance
