// SPDX-License-Identifier: MIT
// Each SPARQL 1.1 Update operation as reads and writes on the caller's write transaction.
#include "query/update/update.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <optional>
#include <set>
#include <tuple>
#include <variant>

#include "storage/rdf_syntax.h"

namespace rkg::query::update {
namespace {

using query::Node;
using storage::kDefaultGraph;
using storage::Quad;
using storage::Term;
using storage::TermId;
using storage::WriteTxn;

/// A ground quad as terms; `graph` unset is the default graph.
struct TermQuad {
  Term s, p, o;
  std::optional<Term> g;
  auto operator<=>(const TermQuad&) const = default;
};

[[noreturn]] void invalid(const std::string& msg) {
  throw UpdateError(UpdateError::Kind::Failed, msg);
}

class Executor {
 public:
  Executor(WriteTxn& txn, const UpdateOptions& o) : txn_(txn), opts_(o) {}

  void run(const ast::UpdateOperation& op) {
    std::visit([&](const auto& x) { apply(x); }, op.v);
    ++result.operations;
  }
  UpdateResult result;

 private:
  Term constant(const Node& n, std::string_view scope = {}) const {
    Term t = n.term();
    if (t.isBlank()) t.value = opts_.blankPrefix + std::string(scope) + t.value;
    return t;
  }

  std::optional<TermId> graphId(const std::string& iri) const {
    auto id = txn_.lookup(Term::iri(iri));
    if (!id || !txn_.graphExists(*id)) return std::nullopt;
    return id;
  }

  void insert(const TermQuad& q) {
    Quad x{txn_.intern(q.s), txn_.intern(q.p), txn_.intern(q.o),
           q.g ? txn_.intern(*q.g) : kDefaultGraph};
    if (txn_.insert(x)) ++result.inserted;
  }
  void erase(const TermQuad& q) {
    auto s = txn_.lookup(q.s), p = txn_.lookup(q.p), o = txn_.lookup(q.o);
    std::optional<TermId> g = kDefaultGraph;
    if (q.g) g = txn_.lookup(*q.g);
    if (s && p && o && g && txn_.erase(Quad{*s, *p, *o, *g})) ++result.deleted;
  }

  TermQuad ground(const ast::QuadPattern& q) const {
    TermQuad t{constant(q.s), constant(q.p), constant(q.o), std::nullopt};
    if (q.graph) t.g = constant(*q.graph);
    return t;
  }

  void apply(const ast::InsertData& d) {
    for (const auto& q : d.quads) insert(ground(q));
  }
  void apply(const ast::DeleteData& d) {
    for (const auto& q : d.quads) erase(ground(q));
  }

  /// The graphs a GraphRefAll names (Default is kDefaultGraph); an error for a missing
  /// named graph unless `silent`.
  std::vector<TermId> targets(const ast::GraphTarget& t, bool silent, std::string_view verb) {
    using K = ast::GraphTarget::Kind;
    switch (t.kind) {
      case K::Default:
        return {kDefaultGraph};
      case K::Named:
        return txn_.namedGraphs();
      case K::All: {
        auto g = txn_.namedGraphs();
        g.insert(g.begin(), kDefaultGraph);
        return g;
      }
      case K::Graph:
        if (auto id = graphId(t.iri)) return {*id};
        if (!silent) invalid(std::string(verb) + ": graph <" + t.iri + "> does not exist");
        return {};
    }
    return {};
  }

  void apply(const ast::Clear& c) {
    for (TermId g : targets(c.target, c.silent, "CLEAR"))
      result.deleted += txn_.clearGraph(g, false);
  }
  void apply(const ast::Drop& d) {
    for (TermId g : targets(d.target, d.silent, "DROP"))
      result.deleted += txn_.clearGraph(g, g != kDefaultGraph);
  }
  void apply(const ast::Create& c) {
    if (graphId(c.graph)) {
      if (!c.silent) invalid("CREATE: graph <" + c.graph + "> already exists");
      return;
    }
    txn_.createGraph(txn_.intern(Term::iri(c.graph)));
  }

  void apply(const ast::Transfer& t) {
    using K = ast::GraphTarget::Kind;
    auto same = [](const ast::GraphTarget& a, const ast::GraphTarget& b) {
      return a.kind == b.kind && (a.kind != K::Graph || a.iri == b.iri);
    };
    if (same(t.from, t.to)) return;
    const char* verb = t.kind == ast::Transfer::Kind::Add    ? "ADD"
                       : t.kind == ast::Transfer::Kind::Move ? "MOVE"
                                                             : "COPY";
    std::optional<TermId> from = kDefaultGraph;
    if (t.from.kind == K::Graph) from = graphId(t.from.iri);
    if (!from) {
      if (!t.silent) invalid(std::string(verb) + ": graph <" + t.from.iri + "> does not exist");
      return;
    }
    TermId to = t.to.kind == K::Graph ? txn_.intern(Term::iri(t.to.iri)) : kDefaultGraph;
    std::vector<Quad> quads;
    storage::QuadPattern pat;
    pat.g = *from;
    auto cursor = txn_.scan(pat);
    for (Quad q; cursor.next(q);) quads.push_back(q);
    cursor = {};
    if (t.kind != ast::Transfer::Kind::Add) result.deleted += txn_.clearGraph(to, false);
    if (to != kDefaultGraph) txn_.createGraph(to);
    for (Quad q : quads) {
      q.g = to;
      if (txn_.insert(q)) ++result.inserted;
    }
    if (t.kind == ast::Transfer::Kind::Move)
      result.deleted += txn_.clearGraph(*from, *from != kDefaultGraph);
  }

  void apply(const ast::Load& l) {
    std::string path;
    try {
      path = loadPath(l.source, opts_.loadDir);
    } catch (const UpdateError&) {
      if (l.silent) return;
      throw;
    }
    storage::ParseOptions po;
    auto syntax = storage::syntaxFromExtension(path);
    po.syntax = syntax.value_or(storage::RdfSyntax::Turtle);
    po.baseIri = l.source;
    po.blankPrefix = opts_.blankPrefix + "l" + std::to_string(result.operations) + "_";
    std::vector<TermQuad> quads;
    try {
      storage::parseFile(
          path, po,
          [&](const storage::TermView& s, const storage::TermView& p, const storage::TermView& o,
              const storage::TermView& g) {
            TermQuad q{Term::fromView(s), Term::fromView(p), Term::fromView(o), std::nullopt};
            if (l.into)
              q.g = Term::iri(*l.into);
            else if (!g.value.empty())
              q.g = Term::fromView(g);
            quads.push_back(std::move(q));
          });
    } catch (const std::exception&) {
      if (l.silent) return;
      throw;
    }
    if (l.into) txn_.createGraph(txn_.intern(Term::iri(*l.into)));
    for (const auto& q : quads) insert(q);
  }

  UpdateDataset dataset(const ast::Modify& m) const {
    UpdateDataset ds;
    bool inText = !m.usingClauses.empty() || m.with;
    if (inText && (!opts_.usingGraphs.empty() || !opts_.usingNamedGraphs.empty()))
      invalid("using-graph-uri/using-named-graph-uri cannot be combined with USING or WITH");
    if (!opts_.usingGraphs.empty() || !opts_.usingNamedGraphs.empty()) {
      ds.defaultGraphs = opts_.usingGraphs;
      ds.namedGraphs = opts_.usingNamedGraphs;
    } else if (!m.usingClauses.empty()) {
      ds.defaultGraphs.emplace();
      ds.namedGraphs.emplace();
      for (const auto& u : m.usingClauses)
        (u.named ? *ds.namedGraphs : *ds.defaultGraphs).push_back(u.iri);
    } else if (m.with) {
      ds.defaultGraphs = std::vector<std::string>{*m.with};
    }
    return ds;
  }

  /// The template quad under `sol`, or nullopt when a variable is unbound or a term lands
  /// where RDF does not allow it.
  std::optional<TermQuad> instantiate(const ast::QuadPattern& q, const Solution& sol,
                                      const std::optional<std::string>& with,
                                      const std::string& scope) const {
    auto term = [&](const Node& n) -> std::optional<Term> {
      if (!n.isVar()) return constant(n, scope);
      auto it = sol.find(n.value);
      if (it == sol.end()) return std::nullopt;
      return it->second;
    };
    auto s = term(q.s), p = term(q.p), o = term(q.o);
    if (!s || !p || !o || s->isLiteral() || !p->isIri()) return std::nullopt;
    TermQuad t{*s, *p, *o, std::nullopt};
    if (q.graph) {
      auto g = term(*q.graph);
      if (!g || !g->isIri()) return std::nullopt;
      t.g = *g;
    } else if (with) {
      t.g = Term::iri(*with);
    }
    return t;
  }

  void apply(const ast::Modify& m) {
    if (!opts_.evaluator)
      throw NotImplemented(
          "DELETE/INSERT ... WHERE needs the query engine, which this build lacks");
    std::vector<Solution> solutions;
    opts_.evaluator->evaluate(txn_, m.where, dataset(m),
                              [&](const Solution& s) { solutions.push_back(s); });
    std::set<TermQuad> dels, ins;
    for (std::size_t i = 0; i < solutions.size(); ++i) {
      std::string scope = "m" + std::to_string(result.operations) + "_" + std::to_string(i) + "_";
      for (const auto& q : m.deleteTemplate)
        if (auto t = instantiate(q, solutions[i], m.with, scope)) dels.insert(std::move(*t));
      for (const auto& q : m.insertTemplate)
        if (auto t = instantiate(q, solutions[i], m.with, scope)) ins.insert(std::move(*t));
    }
    for (const auto& q : dels) erase(q);
    for (const auto& q : ins) insert(q);
  }

  void apply(const ast::DeleteWhere& d) {
    ast::Modify m;
    m.hasDelete = true;
    m.deleteTemplate = d.quads;
    ast::TriplesBlock defaults;
    for (const auto& q : d.quads) {
      ast::TriplePattern tp{q.s, q.p, q.o, {}};
      if (!q.graph) {
        defaults.triples.push_back(std::move(tp));
        continue;
      }
      ast::GraphElement ge;
      ge.name = *q.graph;
      ge.group.elements.push_back(ast::Element{ast::TriplesBlock{{std::move(tp)}}});
      m.where.elements.push_back(ast::Element{std::move(ge)});
    }
    if (!defaults.triples.empty())
      m.where.elements.insert(m.where.elements.begin(), ast::Element{std::move(defaults)});
    apply(m);
  }

  WriteTxn& txn_;
  const UpdateOptions& opts_;
};

}  // namespace

std::string loadPath(const std::string& iri, const std::string& loadDir) {
  auto refuse = [&](const std::string& why) -> std::string {
    throw UpdateError(UpdateError::Kind::Forbidden, "LOAD <" + iri + ">: " + why);
  };
  if (iri.rfind("file:", 0) != 0)
    return refuse("only file: IRIs under the load folder may be loaded");
  if (loadDir.empty()) return refuse("LOAD of files is off (start rkgd with --load-dir)");
  std::string rest = iri.substr(5);
  if (rest.rfind("//", 0) == 0) {  // file://host/path: only an empty host or localhost
    auto slash = rest.find('/', 2);
    std::string host = rest.substr(2, slash == std::string::npos ? std::string::npos : slash - 2);
    if (!host.empty() && host != "localhost") return refuse("remote file host");
    rest = slash == std::string::npos ? "/" : rest.substr(slash);
  }
  std::string path;  // percent-decoded
  for (std::size_t i = 0; i < rest.size(); ++i) {
    if (rest[i] == '%' && i + 2 < rest.size() &&
        std::isxdigit(static_cast<unsigned char>(rest[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(rest[i + 2]))) {
      path += static_cast<char>(std::stoi(rest.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      path += rest[i];
    }
  }
  if (path.find('\0') != std::string::npos) return refuse("bad path");
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path root = fs::weakly_canonical(fs::absolute(loadDir), ec);
  fs::path file = fs::weakly_canonical(fs::path(path), ec);  // resolves .. and symlinks
  if (ec) return refuse("bad path");
  auto [r, f] = std::mismatch(root.begin(), root.end(), file.begin(), file.end());
  if (r != root.end() || f == file.end()) return refuse("outside the load folder");
  return file.string();
}

UpdateResult execute(storage::WriteTxn& txn, const ast::Update& update,
                     const UpdateOptions& options) {
  Executor ex(txn, options);
  for (const auto& op : update.operations) ex.run(op);
  return ex.result;
}

}  // namespace rkg::query::update
