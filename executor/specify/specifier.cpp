// SPDX-License-Identifier: MIT
// The specifier: SPARQL look-ups over the experience graphs, ranking, canonicalization, image
// ranking, tree retargeting and explanations.
#include "executor/specify/specifier.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "executor/specify/detail/sparql_text.h"
#include "storage/bulk_loader.h"

#ifdef RKG_SPECIFY_WITH_SIM
#include "drivers/sim/sim_world.h"
#endif

namespace rkg::executor::specify {

namespace {

constexpr std::string_view kDct = "http://purl.org/dc/terms/";
constexpr std::string_view kSkos = "http://www.w3.org/2004/02/skos/core#";
constexpr double kMainWeight = 2.0, kOtherWeight = 1.0, kActionWeight = 1.5;

std::string localName(std::string_view iri) {
  const auto p = iri.find_last_of("#/");
  return std::string(p == std::string_view::npos ? iri : iri.substr(p + 1));
}

std::string slug(std::string_view text) {
  std::string out(text);
  std::replace(out.begin(), out.end(), ' ', '_');
  return out;
}

const std::string* cell(const query::results::ResultTable& t, const query::results::ResultRow& r,
                        std::string_view var) {
  const int c = t.column(var);
  if (c < 0 || !r[static_cast<std::size_t>(c)]) return nullptr;
  return &r[static_cast<std::size_t>(c)]->value;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void preorder(const bt::NodeSpec& n, const std::function<void(const bt::NodeSpec&)>& f) {
  f(n);
  for (const bt::NodeSpec& c : n.children) preorder(c, f);
}

std::vector<std::string> splitWords(std::string_view s) {
  std::istringstream in{std::string(s)};
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

}  // namespace

std::string_view methodName(Method method) {
  switch (method) {
    case Method::Symbolic:
      return "symbolic";
    case Method::Canonical:
      return "canonical";
    case Method::Image:
      return "image";
    case Method::Combined:
      return "combined";
  }
  return "combined";
}

std::optional<Method> parseMethod(std::string_view name) {
  for (Method m : {Method::Symbolic, Method::Canonical, Method::Image, Method::Combined})
    if (methodName(m) == name) return m;
  return std::nullopt;
}

std::string constraintSignature(std::string_view combinationIri, const bt::NodeSpec& tree) {
  std::string types;
  preorder(tree, [&](const bt::NodeSpec& n) {
    if (const std::string* c = n.params.find("constraint"))
      types += (types.empty() ? "" : ",") + *c;
  });
  std::string comb = localName(combinationIri);
  if (const auto p = comb.find("Combination"); p != std::string::npos) comb.erase(p);
  return comb + ":" + types;
}

// ---------------------------------------------------------------- the specifier

Specifier::Specifier(SpecifierConfig config)
    : config_(std::move(config)), vocab_(config_.namespaces), codec_(vocab_) {
  if (config_.knowledgePrefix.empty()) config_.knowledgePrefix = vocab_.knowledgePrefix();
  if (config_.taxonomyGraph.empty()) config_.taxonomyGraph = config_.namespaces.graphs + "taxonomy";
  if (config_.wordnetGraph.empty()) config_.wordnetGraph = config_.namespaces.graphs + "wordnet";
}

Specifier::~Specifier() = default;

query::results::ResultTable Specifier::select(const storage::Snapshot& snapshot,
                                              std::string_view sparql) const {
  query::CollectingSink sink;
  engine_.execute(snapshot, sparql, {}, sink);
  return sink.result().table;
}

task::TripleSet Specifier::graphTriples(const storage::Snapshot& snapshot,
                                        std::string_view graph) const {
  query::CollectingSink sink;
  engine_.execute(
      snapshot, "CONSTRUCT { ?s ?p ?o } WHERE { GRAPH " + detail::iriRef(graph) + " { ?s ?p ?o } }",
      {}, sink);
  task::TripleSet out;
  for (const auto& t : sink.triples()) out.add(t[0], t[1], t[2]);
  return out;
}

cv::Mat Specifier::renderFrame(const std::string& sceneFile, unsigned seed) const {
#ifdef RKG_SPECIFY_WITH_SIM
  drivers::sim::WorldOptions options;
  options.seed = seed;
  options.camera.render.noiseSigma = 0;
  // Half the D405's resolution: the descriptor works at 320x240 anyway (ImageIndex::describe).
  options.camera.intrinsics = {320, 240, 196.5, 196.5, 156.5, 120.5};
  auto world = drivers::sim::SimWorld::fromFile(config_.scenesDir + "/" + sceneFile, options);
  return world->camera().renderNow().color.clone();
#else
  (void)sceneFile;
  (void)seed;
  throw std::runtime_error("rkg_specify was built without the simulator: no frames");
#endif
}

const ImageIndex& Specifier::imageIndex(const storage::Snapshot& snapshot) const {
  const std::string kb = detail::iriRef(config_.kbNamespace);
  const auto table = select(snapshot, detail::prefixes(config_) +
                                          "SELECT ?task ?scene ?seed WHERE { GRAPH ?g { "
                                          "?task kgs:hasContext ?c ; kb:initialFrame ?f . "
                                          "?f kb:sceneFile ?scene ; kb:sceneSeed ?seed } " +
                                          detail::kbFilter(config_) + " } ORDER BY ?task");
  std::string key;
  std::vector<std::tuple<std::string, std::string, unsigned>> frames;
  for (const auto& r : table.rows) {
    const std::string task = *cell(table, r, "task"), scene = *cell(table, r, "scene");
    const unsigned seed = static_cast<unsigned>(std::stoul(*cell(table, r, "seed")));
    key += task + "|" + scene + "|" + std::to_string(seed) + "\n";
    frames.emplace_back(task, scene, seed);
  }
  std::lock_guard lock(imageMutex_);
  if (!images_ || key != imageKey_) {
    std::vector<cv::Mat> images;
    std::vector<std::string> keys;
    for (const auto& [task, scene, seed] : frames) {
      images.push_back(renderFrame(scene, seed));
      keys.push_back(task);
    }
    images_ = std::make_unique<ImageIndex>(images, keys);
    imageKey_ = key;
  }
  return *images_;
}

namespace {

/// What the experiences use: labels, concepts, co-occurrence.
struct KbFacts {
  std::vector<std::string> labels;
  std::set<std::string> concepts;
  /// Concepts of the object an experience grasps (its context's first mention): the only
  /// ones a context's first mention is matched to (an experience that moved a pen into a
  /// box does not say how to grasp a box).
  std::set<std::string> grasped;
  /// Concepts of the other objects (destinations): the ones a later mention is matched to.
  std::set<std::string> placed;
  std::map<std::string, std::set<std::string>> cooccurring;
  std::map<std::string, int> experienceCount;
};

}  // namespace

struct Specifier::Candidate {
  ExperienceMatch match;
  std::set<std::size_t> mentions;
};

std::vector<ExperienceMatch> Specifier::lookUp(const storage::Snapshot& snapshot,
                                               const ParsedContext& parsed,
                                               const std::vector<ConceptMatch>* concepts,
                                               const std::vector<std::string>& labels) const {
  // One VALUES row per mention: its index and what it is matched by.
  std::string values, match, filter;
  if (concepts == nullptr) {
    values = "VALUES (?i ?term) {";
    for (std::size_t i = 0; i < parsed.mentions.size(); ++i)
      values += " (" + std::to_string(i) + " " + detail::stringLiteral(parsed.mentions[i]) + ")";
    values += " }";
    filter = "FILTER(LCASE(STR(?olabel)) = ?term)";
  } else {
    values = "VALUES (?i ?term) {";
    for (std::size_t i = 0; i < concepts->size(); ++i)
      if (!(*concepts)[i].matched.empty())
        values += " (" + std::to_string(i) + " " + detail::iriRef((*concepts)[i].matched) + ")";
    values += " }";
    match = "?obj owl:sameAs ?term .";
  }
  const auto table = select(
      snapshot, detail::prefixes(config_) +
                    "SELECT ?g ?task ?ctxLabel ?action ?i ?term ?olabel WHERE { " + values +
                    " GRAPH ?g { ?task a kgs:Task ; kgs:hasContext ?ctx ; kgs:usesObject ?obj . "
                    "?ctx rdfs:label ?ctxLabel . ?obj rdfs:label ?olabel . " +
                    match +
                    " OPTIONAL { ?task sem:eventType ?action } "
                    "FILTER NOT EXISTS { ?task kgs:hasTaskState kgs:Failed } } " +
                    detail::kbFilter(config_) + " " + filter + " } ORDER BY ?task");
  std::map<std::string, Candidate> byTask;
  for (const auto& r : table.rows) {
    const std::size_t i = std::stoul(*cell(table, r, "i"));
    // The object's role in the experience must be the mention's: the grasped object (the
    // experience context's first mention) for the first, a destination for the others.
    const ParsedContext theirs = parseContext(*cell(table, r, "ctxLabel"), labels);
    const auto role = std::find(theirs.mentions.begin(), theirs.mentions.end(),
                                lowerCase(*cell(table, r, "olabel")));
    if (role != theirs.mentions.end() && (role == theirs.mentions.begin()) != (i == 0)) continue;
    Candidate& c = byTask[*cell(table, r, "task")];
    c.match.task = *cell(table, r, "task");
    c.match.graph = *cell(table, r, "g");
    c.match.context = *cell(table, r, "ctxLabel");
    std::string action;
    if (const std::string* a = cell(table, r, "action")) action = localName(*a);
    if (action.empty()) action = parseContext(c.match.context, {}).action;
    c.match.actionMatched = !parsed.action.empty() && action == parsed.action;
    if (c.mentions.insert(i).second) c.match.matchedConcepts.push_back(*cell(table, r, "term"));
  }
  // The constraints are about the grasped object: when some experience matches the first
  // mention, those that do not (a destination and the action only) are no candidates.
  const bool mainMatched = std::any_of(byTask.begin(), byTask.end(),
                                       [](const auto& e) { return e.second.mentions.count(0); });
  std::vector<ExperienceMatch> out;
  for (auto& [task, c] : byTask) {
    if (mainMatched && c.mentions.count(0) == 0) continue;
    double score = c.match.actionMatched ? kActionWeight : 0;
    for (std::size_t i : c.mentions) score += i == 0 ? kMainWeight : kOtherWeight;
    // An experience about more objects than the context names fits it less well.
    c.match.score = score;
    const task::TaskDescription d = codec_.fromRdf(graphTriples(snapshot, c.match.graph));
    if (!d.tree) continue;
    c.match.signature = constraintSignature(d.combination, *d.tree);
    c.match.score -= 0.25 * static_cast<double>(d.objects.size() > c.mentions.size()
                                                    ? d.objects.size() - c.mentions.size()
                                                    : 0);
    out.push_back(std::move(c.match));
  }
  std::stable_sort(out.begin(), out.end(), [](const ExperienceMatch& a, const ExperienceMatch& b) {
    return a.score > b.score;
  });
  return out;
}

Specification Specifier::specify(const storage::Snapshot& snapshot,
                                 const SpecifyRequest& request) const {
  Specification spec;
  spec.method = request.method;
  spec.context = request.context;
  spec.taskIri = request.taskIri;
  const bool symbolicOnly = request.method == Method::Symbolic;
  const bool useTaxonomy =
      request.method == Method::Canonical || request.method == Method::Combined;

  // What the knowledge base knows: object labels and concepts.
  KbFacts facts;
  {
    const auto t = select(snapshot, detail::prefixes(config_) +
                                        "SELECT ?task ?olabel ?same ?cl WHERE { GRAPH ?g { "
                                        "?task a kgs:Task ; kgs:usesObject ?o . ?o rdfs:label "
                                        "?olabel OPTIONAL { ?o owl:sameAs ?same } OPTIONAL { "
                                        "?task kgs:hasContext/rdfs:label ?cl } } " +
                                        detail::kbFilter(config_) + " }");
    std::map<std::string, std::set<std::string>> conceptsOf;
    std::set<std::string> labels;
    for (const auto& r : t.rows) {
      labels.insert(lowerCase(*cell(t, r, "olabel")));
      if (const std::string* s = cell(t, r, "same")) conceptsOf[*cell(t, r, "task")].insert(*s);
    }
    facts.labels.assign(labels.begin(), labels.end());
    for (const auto& r : t.rows) {
      const std::string* s = cell(t, r, "same");
      const std::string* cl = cell(t, r, "cl");
      if (s == nullptr || cl == nullptr) continue;
      const ParsedContext pc = parseContext(*cl, facts.labels);
      const std::string label = lowerCase(*cell(t, r, "olabel"));
      for (std::size_t k = 0; k < pc.mentions.size(); ++k)
        if (pc.mentions[k] == label) (k == 0 ? facts.grasped : facts.placed).insert(*s);
    }
    for (const auto& [task, cs] : conceptsOf)
      for (const std::string& c : cs) {
        facts.concepts.insert(c);
        ++facts.experienceCount[c];
        for (const std::string& o : cs)
          if (o != c) facts.cooccurring[c].insert(o);
      }
  }
  Taxonomy taxonomy;
  if (useTaxonomy) {
    const std::string g = detail::iriRef(config_.taxonomyGraph);
    const auto labels =
        select(snapshot,
               "SELECT ?c ?l ?pref WHERE { GRAPH " + g +
                   " { { ?c <http://www.w3.org/2000/01/rdf-schema#label> ?l BIND(true AS ?pref) }"
                   " UNION { ?c <" +
                   std::string(kSkos) + "altLabel> ?l BIND(false AS ?pref) } } }");
    for (const auto& r : labels.rows)
      taxonomy.addLabel(*cell(labels, r, "c"), *cell(labels, r, "l"),
                        *cell(labels, r, "pref") == "true");
    const auto links =
        select(snapshot, "SELECT ?s ?p ?o WHERE { GRAPH " + g + " { ?s ?p ?o FILTER(?p IN (<" +
                             std::string(kDct) + "subject>, <" + std::string(kSkos) +
                             "broader>)) } } ORDER BY ?s ?p ?o");
    for (const auto& r : links.rows)
      taxonomy.addLink(*cell(links, r, "s"), *cell(links, r, "p"), *cell(links, r, "o"));
  }

  // WordNet, when its graph is in the store: the synsets of the concepts experiences use.
  std::unique_ptr<WordNetClimber> wordnet;
  if (useTaxonomy) {
    bool present = false;
    for (const storage::TermId g : snapshot.namedGraphs())
      present = present || snapshot.decode(g).value == config_.wordnetGraph;
    if (present) {
      const auto t =
          select(snapshot, "SELECT ?c ?s WHERE { GRAPH " + detail::iriRef(config_.taxonomyGraph) +
                               " { ?c <" + std::string(kSkos) + "exactMatch> ?s } }");
      std::map<std::string, std::string> mapped;
      for (const auto& r : t.rows)
        if (facts.concepts.count(*cell(t, r, "c")) != 0)
          mapped[*cell(t, r, "s")] = *cell(t, r, "c");
      wordnet = std::make_unique<WordNetClimber>(
          [this, &snapshot](const std::string& q) { return select(snapshot, q); },
          config_.wordnetGraph, std::move(mapped));
    }
  }

  std::vector<std::string> phrases = facts.labels;
  if (useTaxonomy)
    for (std::string& p : taxonomy.phrases()) phrases.push_back(std::move(p));
  std::function<bool(std::string_view)> isNoun;
  if (wordnet) isNoun = [&wordnet](std::string_view p) { return wordnet->isNoun(p); };
  spec.parsed = parseContext(request.context, phrases, isNoun);

  if (useTaxonomy) {
    std::vector<std::string> resolved;
    for (std::size_t i = 0; i < spec.parsed.mentions.size(); ++i) {
      const std::string& m = spec.parsed.mentions[i];
      // A label or synonym of a concept experiences use in the same role (the first mention:
      // one they grasp; a later one: one they place something in or on);
      // else WordNet's hypernyms; else the DBpedia slice's categories.
      const std::set<std::string>& role = i == 0 ? facts.grasped : facts.placed;
      const std::set<std::string>& known = role.empty() ? facts.concepts : role;
      ConceptMatch c;
      const std::string heard = taxonomy.lookUp(m).first;
      if (wordnet && (heard.empty() || known.count(heard) == 0)) c = wordnet->climb(m, &known);
      if (c.matched.empty())
        c = taxonomy.canonicalize(m, known, facts.cooccurring, facts.experienceCount, resolved);
      if (!c.matched.empty()) resolved.push_back(c.matched);
      spec.concepts.push_back(std::move(c));
    }
  }

  std::vector<std::pair<std::string, double>> imageRank;
  auto similarityOf = [&](const std::string& task) -> std::optional<double> {
    for (const auto& [k, s] : imageRank)
      if (k == task) return s;
    return std::nullopt;
  };
  if (!request.image.empty() &&
      (request.method == Method::Image || request.method == Method::Combined))
    imageRank = imageIndex(snapshot).rank(request.image);

  if (request.method != Method::Image && !spec.parsed.mentions.empty()) {
    spec.ranking =
        lookUp(snapshot, spec.parsed, symbolicOnly ? nullptr : &spec.concepts, facts.labels);
  }

  if (!spec.ranking.empty()) {
    spec.path = symbolicOnly ? "symbolic" : "canonical";
    for (ExperienceMatch& m : spec.ranking) m.imageSimilarity = similarityOf(m.task);
    // The best-scored experiences; if they disagree on the constraint set, break the tie.
    const double best = spec.ranking.front().score;
    std::map<std::string, std::vector<const ExperienceMatch*>> groups;
    for (const ExperienceMatch& m : spec.ranking)
      if (m.score >= best - 1e-9) groups[m.signature].push_back(&m);
    const ExperienceMatch* chosen = groups.begin()->second.front();
    if (groups.size() > 1) {
      if (!imageRank.empty()) {
        double top = -1;
        for (const auto& [sig, members] : groups)
          for (const ExperienceMatch* m : members)
            if (m->imageSimilarity && *m->imageSimilarity > top)
              top = *m->imageSimilarity, chosen = m;
        spec.path += "+image";
        spec.notes.push_back(
            "equally scored experiences disagree on the constraints; the most "
            "similar initial frame decided");
      } else {
        std::size_t most = 0;
        for (const auto& [sig, members] : groups)
          if (members.size() > most) most = members.size(), chosen = members.front();
        spec.notes.push_back(
            "equally scored experiences disagree on the constraints; the "
            "constraint set of most of them was taken");
      }
    }
    spec.chosen = chosen->task;
  } else if (!imageRank.empty()) {
    spec.path = "image";
    if (request.method == Method::Combined)
      spec.notes.push_back("no experience matches the context's concepts; fell back to the image");
    for (std::size_t i = 0; i < imageRank.size() && i < 5; ++i) {
      ExperienceMatch m;
      m.task = imageRank[i].first;
      m.imageSimilarity = imageRank[i].second;
      m.score = imageRank[i].second;
      spec.ranking.push_back(std::move(m));
    }
    spec.chosen = imageRank.front().first;
  } else {
    spec.path = "none";
    spec.notes.push_back(request.method == Method::Image ? "no image was given"
                                                         : "no experience matches the context");
  }
  if (spec.ranking.size() > 5) spec.ranking.resize(5);
  if (!spec.chosen.empty()) finish(snapshot, spec);
  return spec;
}

void Specifier::finish(const storage::Snapshot& snapshot, Specification& spec) const {
  const auto t =
      select(snapshot, "SELECT ?g WHERE { GRAPH ?g { " + detail::iriRef(spec.chosen) + " a <" +
                           vocab_.kgs("Task") + "> } " + detail::kbFilter(config_) + " }");
  if (t.rows.empty()) return;
  const std::string graph = *cell(t, t.rows.front(), "g");
  for (ExperienceMatch& m : spec.ranking)
    if (m.graph.empty() && m.task == spec.chosen) m.graph = graph;
  const task::TaskDescription exp = codec_.fromRdf(graphTriples(snapshot, graph));
  if (!exp.tree) return;
  spec.found = true;
  spec.combination = exp.combination;
  spec.controlMode = exp.controlMode;
  spec.signature = constraintSignature(exp.combination, *exp.tree);

  // The new task's objects, one per mention.
  const std::string taskIri = spec.taskIri.empty() ? vocab_.kgr("specified") : spec.taskIri;
  for (std::size_t i = 0; i < spec.parsed.mentions.size(); ++i) {
    task::TaskObject o;
    o.iri = taskIri + "_" + slug(spec.parsed.mentions[i]);
    o.label = spec.parsed.mentions[i];
    if (i < spec.concepts.size() && !spec.concepts[i].heard.empty())
      o.sameAs.push_back(spec.concepts[i].heard);
    spec.objects.push_back(std::move(o));
  }

  // The experience's objects by role: in the order the tree first targets (names) them.
  std::vector<std::string> oldTargets, oldNames;
  auto note = [](std::vector<std::string>& v, const std::string& w) {
    if (std::find(v.begin(), v.end(), w) == v.end()) v.push_back(w);
  };
  preorder(*exp.tree, [&](const bt::NodeSpec& n) {
    if (const std::string* ts = n.params.find("targets"))
      for (const std::string& w : splitWords(*ts)) note(oldTargets, w);
    if (const std::string* ps = n.params.find("points"))
      for (const std::string& w : splitWords(*ps)) {
        const std::string name = w.substr(0, w.find('.'));
        if (name != "gripper") note(oldNames, name);
      }
    if (const std::string* o = n.params.find("object")) note(oldNames, *o);
  });
  std::map<std::string, std::string> sameAsOf;
  for (const task::TaskObject& o : exp.objects)
    if (!o.sameAs.empty()) sameAsOf[o.iri] = o.sameAs.front();
  std::map<std::string, std::string> newTarget, newName;
  for (std::size_t k = 0; k < oldTargets.size() && k < spec.objects.size(); ++k) {
    newTarget[oldTargets[k]] = spec.objects[k].iri;
    // A new object of another matched than the experience's gets its own scene name.
    const auto s = sameAsOf.find(oldTargets[k]);
    const bool same = s != sameAsOf.end() && !spec.objects[k].sameAs.empty() &&
                      spec.objects[k].sameAs.front() == s->second;
    if (!same && !spec.objects[k].sameAs.empty() && k < oldNames.size())
      newName[oldNames[k]] = slug(spec.objects[k].label);
  }
  spec.tree = exp.tree;
  std::function<void(bt::NodeSpec&)> walk = [&](bt::NodeSpec& n) {
    auto rewrite = [&](const char* param, bool names) {
      const std::string* v = n.params.find(param);
      if (v == nullptr) return;
      std::string out;
      for (std::string w : splitWords(*v)) {
        if (names) {
          const auto dot = w.find('.');
          const auto it = newName.find(w.substr(0, dot));
          if (it != newName.end()) w = it->second + (dot == std::string::npos ? "" : w.substr(dot));
        } else if (const auto it = newTarget.find(w); it != newTarget.end()) {
          w = it->second;
        }
        out += (out.empty() ? "" : " ") + w;
      }
      n.params.set(param, out);
    };
    rewrite("targets", false);
    rewrite("points", true);
    rewrite("object", true);
    for (bt::NodeSpec& c : n.children) walk(c);
  };
  walk(*spec.tree);
  preorder(*spec.tree, [&](const bt::NodeSpec& n) {
    if (const std::string* c = n.params.find("constraint")) {
      Constraint k;
      k.type = *c;
      k.node = n.name;
      if (const std::string* ts = n.params.find("targets")) k.targets = splitWords(*ts);
      if (const std::string* p = n.params.find("points")) k.points = *p;
      spec.constraints.push_back(std::move(k));
    }
  });
}

// ---------------------------------------------------------------- explanations

task::TripleSet Specifier::explanationTriples(const Specification& spec,
                                              std::string_view taskIri) const {
  const std::string kb = config_.kbNamespace;
  const std::string rdfType = task::Vocabulary::rdf("type");
  const std::string xsdInt = task::Vocabulary::xsd("integer");
  const std::string xsdDouble = task::Vocabulary::xsd("double");
  const std::string s = std::string(taskIri) + "_specification";
  task::TripleSet out;
  out.addIri(std::string(taskIri), kb + "specifiedBy", s);
  out.addIri(s, rdfType, kb + "Specification");
  out.addLiteral(s, kb + "method", methodName(spec.method));
  out.addLiteral(s, kb + "decidedBy", spec.path);
  out.addLiteral(s, kb + "context", spec.context);
  if (!spec.parsed.action.empty()) out.addIri(s, kb + "action", kb + spec.parsed.action);
  out.addLiteral(s, kb + "found", spec.found ? "true" : "false", task::Vocabulary::xsd("boolean"));
  if (!spec.chosen.empty()) out.addIri(s, kb + "usedExperience", spec.chosen);
  if (!spec.signature.empty()) out.addLiteral(s, kb + "constraintSet", spec.signature);
  for (const std::string& n : spec.notes) out.addLiteral(s, task::Vocabulary::rdfs("comment"), n);
  for (std::size_t i = 0; i < spec.concepts.size(); ++i) {
    const ConceptMatch& c = spec.concepts[i];
    const std::string ci = s + "_concept" + std::to_string(i + 1);
    out.addIri(s, kb + "hasConceptMatch", ci);
    out.addIri(ci, rdfType, kb + "ConceptMatch");
    out.addLiteral(ci, kb + "mention", c.mention);
    out.addLiteral(ci, kb + "via", c.via);
    if (!c.heard.empty()) out.addIri(ci, kb + "heardConcept", c.heard);
    if (!c.matched.empty()) out.addIri(ci, kb + "matchedConcept", c.matched);
    if (!c.tieBreak.empty()) out.addIri(ci, kb + "tieBrokenBy", c.tieBreak);
    if (!c.route.empty()) out.addLiteral(ci, kb + "route", c.route);
    out.addLiteral(ci, kb + "pathLength", std::to_string(c.path.size()), xsdInt);
    for (std::size_t k = 0; k < c.path.size(); ++k) {
      const std::string st = ci + "_step" + std::to_string(k + 1);
      out.addIri(ci, kb + "hasStep", st);
      out.addIri(st, rdfType, task::Vocabulary::rdf("Statement"));
      out.addLiteral(st, kb + "stepIndex", std::to_string(k + 1), xsdInt);
      out.addIri(st, task::Vocabulary::rdf("subject"), c.path[k].subject);
      out.addIri(st, task::Vocabulary::rdf("predicate"), c.path[k].predicate);
      out.addIri(st, task::Vocabulary::rdf("object"), c.path[k].object);
    }
  }
  for (std::size_t i = 0; i < spec.ranking.size(); ++i) {
    const ExperienceMatch& m = spec.ranking[i];
    const std::string mi = s + "_match" + std::to_string(i + 1);
    out.addIri(s, kb + "hasExperienceMatch", mi);
    out.addIri(mi, rdfType, kb + "ExperienceMatch");
    out.addIri(mi, kb + "experience", m.task);
    out.addLiteral(mi, kb + "rank", std::to_string(i + 1), xsdInt);
    out.addLiteral(mi, kb + "score", std::to_string(m.score), xsdDouble);
    if (m.imageSimilarity)
      out.addLiteral(mi, kb + "imageSimilarity", std::to_string(*m.imageSimilarity), xsdDouble);
    if (!m.signature.empty()) out.addLiteral(mi, kb + "constraintSet", m.signature);
    for (const std::string& c : m.matchedConcepts) {
      if (c.find("://") != std::string::npos)
        out.addIri(mi, kb + "matchedConcept", c);
      else
        out.addLiteral(mi, kb + "matchedLabel", c);
    }
  }
  return out;
}

nlohmann::json toJson(const Specification& spec) {
  nlohmann::json j;
  j["found"] = spec.found;
  j["method"] = std::string(methodName(spec.method));
  j["decidedBy"] = spec.path;
  j["context"] = spec.context;
  j["action"] = spec.parsed.action;
  j["mentions"] = spec.parsed.mentions;
  j["experience"] = spec.chosen;
  j["constraintSet"] = spec.signature;
  j["combination"] = spec.combination;
  j["controlMode"] = spec.controlMode;
  j["constraints"] = nlohmann::json::array();
  for (const Constraint& c : spec.constraints)
    j["constraints"].push_back(
        {{"type", c.type}, {"node", c.node}, {"targets", c.targets}, {"points", c.points}});
  if (spec.tree) j["tree"] = bt::toString(*spec.tree);
  nlohmann::json ex;
  ex["concepts"] = nlohmann::json::array();
  for (const ConceptMatch& c : spec.concepts) {
    nlohmann::json p = nlohmann::json::array();
    for (const TaxonomyStep& s : c.path) p.push_back({s.subject, s.predicate, s.object});
    ex["concepts"].push_back({{"mention", c.mention},
                              {"heard", c.heard},
                              {"matched", c.matched},
                              {"via", c.via},
                              {"path", p},
                              {"route", c.route},
                              {"tieBreak", c.tieBreak}});
  }
  ex["experiences"] = nlohmann::json::array();
  for (const ExperienceMatch& m : spec.ranking) {
    nlohmann::json e{{"experience", m.task},
                     {"context", m.context},
                     {"score", m.score},
                     {"actionMatched", m.actionMatched},
                     {"matched", m.matchedConcepts},
                     {"constraintSet", m.signature}};
    if (m.imageSimilarity) e["imageSimilarity"] = *m.imageSimilarity;
    ex["experiences"].push_back(std::move(e));
  }
  ex["notes"] = spec.notes;
  j["explanation"] = std::move(ex);
  return j;
}

std::size_t loadKnowledgeBase(storage::QuadStore& store, const std::string& kbDir,
                              const SpecifierConfig& config) {
  const Specifier defaults(config);
  auto txn = store.write();
  storage::BulkLoader loader(txn);
  storage::LoadOptions trig;
  trig.syntax = storage::RdfSyntax::TriG;
  trig.baseIri = "file://" + kbDir + "/experiences.trig";
  loader.loadString(readFile(kbDir + "/experiences.trig"), trig);
  storage::LoadOptions ttl;
  ttl.syntax = storage::RdfSyntax::Turtle;
  ttl.graph = storage::Term::iri(defaults.config().taxonomyGraph);
  ttl.baseIri = "file://" + kbDir + "/taxonomy.ttl";
  loader.loadString(readFile(kbDir + "/taxonomy.ttl"), ttl);
  if (std::filesystem::exists(kbDir + "/wordnet.ttl")) {
    ttl.baseIri = "file://" + kbDir + "/wordnet.ttl";
    loader.loadString(readFile(kbDir + "/wordnet.ttl"), ttl);
  }
  const storage::LoadResult r = loader.finish();
  txn.commit();
  return r.added;
}

}  // namespace rkg::executor::specify
