// SPDX-License-Identifier: MIT
// WordNet nouns: data.noun to N-Triples, the bulk load, morphy's noun rules and the climb.
#include "executor/specify/wordnet.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "executor/specify/context_parser.h"
#include "executor/specify/detail/sparql_text.h"
#include "storage/bulk_loader.h"
#include "storage/term.h"

namespace rkg::executor::specify {

namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::string synsetIri(std::string_view offset) {
  return std::string(kWordNetNamespace) + "n" + std::string(offset);
}

void appendLiteral(std::string& out, std::string_view text) {
  out += '"';
  storage::appendEscapedString(out, text);
  out += "\"@en";
}

std::string lemmaText(std::string_view word) {
  std::string out(word);
  std::replace(out.begin(), out.end(), '_', ' ');
  return out;
}

const std::string& cellOf(const query::results::ResultTable& t, const query::results::ResultRow& r,
                          std::string_view var) {
  static const std::string empty;
  const int c = t.column(var);
  if (c < 0 || !r[static_cast<std::size_t>(c)]) return empty;
  return r[static_cast<std::size_t>(c)]->value;
}

std::string skos(std::string_view local) {
  return "<" + std::string(kSkosNamespace) + std::string(local) + ">";
}

}  // namespace

std::string defaultWordNetDir() {
  if (const char* env = std::getenv("RKG_WORDNET_DIR"); env != nullptr && *env != '\0') return env;
  return "/usr/share/wordnet";
}

std::string convertWordNetNouns(const std::string& dataNounPath, WordNetStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  std::ifstream in(dataNounPath, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + dataNounPath);
  WordNetStats s;
  std::string out;
  out.reserve(64u << 20);
  const std::string type = "<http://www.w3.org/1999/02/22-rdf-syntax-ns#type>";
  const std::string conceptClass = skos("Concept"), pref = skos("prefLabel"),
                    alt = skos("altLabel"), def = skos("definition"), broader = skos("broader"),
                    narrower = skos("narrower");
  std::string line;
  std::size_t lineNo = 0;
  std::vector<std::string_view> f;
  while (std::getline(in, line)) {
    ++lineNo;
    if (line.empty() || line[0] == ' ') continue;  // the licence header
    const std::size_t bar = line.find(" | ");
    const std::string_view head = std::string_view(line).substr(0, bar);
    f.clear();
    for (std::size_t p = 0; p < head.size();) {
      const std::size_t q = std::min(head.find(' ', p), head.size());
      if (q > p) f.push_back(head.substr(p, q - p));
      p = q + 1;
    }
    auto bad = [&] {
      throw std::runtime_error(dataNounPath + ":" + std::to_string(lineNo) +
                               ": not a WordNet data line");
    };
    if (f.size() < 4 || f[2] != "n") bad();
    const std::string subject = "<" + synsetIri(f[0]) + "> ";
    out += subject + type + " " + conceptClass + " .\n";
    const std::size_t words = std::strtoul(std::string(f[3]).c_str(), nullptr, 16);
    if (4 + 2 * words >= f.size()) bad();
    for (std::size_t w = 0; w < words; ++w) {
      out += subject + (w == 0 ? pref : alt) + " ";
      appendLiteral(out, lemmaText(f[4 + 2 * w]));
      out += " .\n";
      ++s.lemmas;
    }
    std::size_t p = 4 + 2 * words;
    const std::size_t pointers = std::strtoul(std::string(f[p]).c_str(), nullptr, 10);
    ++p;
    if (p + 4 * pointers > f.size()) bad();
    for (std::size_t k = 0; k < pointers; ++k, p += 4) {
      const std::string_view sym = f[p], target = f[p + 1], pos = f[p + 2];
      if (pos != "n") continue;
      if (sym == "@" || sym == "@i") {
        out += subject + broader + " <" + synsetIri(target) + "> .\n";
        ++s.hypernyms;
      } else if (sym == "~" || sym == "~i") {
        out += subject + narrower + " <" + synsetIri(target) + "> .\n";
        ++s.hyponyms;
      }
    }
    if (bar != std::string::npos) {
      std::string_view gloss = std::string_view(line).substr(bar + 3);
      while (!gloss.empty() && (gloss.back() == ' ' || gloss.back() == '\r'))
        gloss.remove_suffix(1);
      out += subject + def + " ";
      appendLiteral(out, gloss);
      out += " .\n";
    }
    ++s.synsets;
  }
  s.parseMs = msSince(t0);
  if (stats != nullptr) *stats = s;
  return out;
}

std::string convertWordNetSenses(const std::string& indexNounPath, WordNetStats* stats) {
  std::ifstream in(indexNounPath, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + indexNounPath);
  std::string out;
  const std::string rdf = "http://www.w3.org/1999/02/22-rdf-syntax-ns#";
  std::string line;
  std::size_t lineNo = 0, polysemous = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (line.empty() || line[0] == ' ') continue;
    std::istringstream f(line);
    std::string lemma, pos;
    std::size_t senses = 0, pointers = 0;
    f >> lemma >> pos >> senses >> pointers;
    if (!f || pos != "n")
      throw std::runtime_error(indexNounPath + ":" + std::to_string(lineNo) +
                               ": not a WordNet index line");
    if (senses < 2) continue;
    std::string skip;
    for (std::size_t k = 0; k < pointers + 2; ++k) f >> skip;  // pointer symbols, counts
    std::string subject = "<" + std::string(kWordNetNamespace) + "w/";
    static const char* hex = "0123456789ABCDEF";
    for (unsigned char c : lemma) {
      if (std::isalnum(c) || c == '_' || c == '-' || c == '.') {
        subject += static_cast<char>(c);
      } else {
        subject += '%';
        subject += hex[c >> 4];
        subject += hex[c & 15];
      }
    }
    subject += "> ";
    out += subject + "<" + rdf + "type> <" + rdf + "Seq> .\n";
    out += subject + "<http://www.w3.org/2000/01/rdf-schema#label> ";
    appendLiteral(out, lemmaText(lemma));
    out += " .\n";
    for (std::size_t k = 1; k <= senses; ++k) {
      std::string offset;
      f >> offset;
      if (!f) break;
      out += subject + "<" + rdf + "_" + std::to_string(k) + "> <" + synsetIri(offset) + "> .\n";
    }
    ++polysemous;
  }
  if (stats != nullptr) stats->polysemous = polysemous;
  return out;
}

WordNetStats loadWordNet(storage::QuadStore& store, const std::string& dir,
                         const std::string& graph) {
  WordNetStats s;
  const std::string text = convertWordNetNouns(dir + "/data.noun", &s);
  const auto t1 = std::chrono::steady_clock::now();
  const std::string senses = std::filesystem::exists(dir + "/index.noun")
                                 ? convertWordNetSenses(dir + "/index.noun", &s)
                                 : std::string();
  s.parseMs += msSince(t1);
  const auto t0 = std::chrono::steady_clock::now();
  auto txn = store.write();
  const storage::TermId g = txn.intern(storage::Term::iri(graph));
  txn.clearGraph(g, false);
  storage::BulkLoader loader(txn);
  storage::LoadOptions o;
  o.syntax = storage::RdfSyntax::NTriples;
  o.graph = storage::Term::iri(graph);
  loader.loadString(text, o);
  if (!senses.empty()) loader.loadString(senses, o);
  loader.loadString(
      "<" + graph + "> <http://purl.org/dc/terms/source> \"WordNet 3.0 data.noun\" .\n", o);
  s.quads = loader.finish().statements;
  txn.commit();
  s.loadMs = msSince(t0);
  return s;
}

WordNetStats ensureWordNet(storage::QuadStore& store, const std::string& dir,
                           const std::string& graph) {
  {
    const storage::Snapshot snap = store.read();
    for (const storage::TermId g : snap.namedGraphs())
      if (snap.decode(g).value == graph) return {};
  }
  if (!std::filesystem::exists(dir + "/data.noun")) return {};
  return loadWordNet(store, dir, graph);
}

std::vector<std::string> nounForms(std::string_view word) {
  std::vector<std::string> out{std::string(word)};
  auto add = [&](std::string_view suffix, std::string_view replacement) {
    if (word.size() > suffix.size() + 1 && word.ends_with(suffix)) {
      std::string f(word.substr(0, word.size() - suffix.size()));
      f += replacement;
      if (std::find(out.begin(), out.end(), f) == out.end()) out.push_back(std::move(f));
    }
  };
  // WordNet's morphy, nouns: "s" -> "", "ses" -> "s", "xes" -> "x", "zes" -> "z",
  // "ches" -> "ch", "shes" -> "sh", "men" -> "man", "ies" -> "y".
  add("ies", "y");
  add("ses", "s");
  add("xes", "x");
  add("zes", "z");
  add("ches", "ch");
  add("shes", "sh");
  add("men", "man");
  if (!word.ends_with("ss")) add("s", "");
  return out;
}

// ---------------------------------------------------------------- the climb

WordNetClimber::WordNetClimber(Select select, std::string graph,
                               std::map<std::string, std::string> mapped)
    : select_(std::move(select)), graph_(std::move(graph)), mapped_(std::move(mapped)) {
  for (const auto& entry : mapped_) mappedAncestors_[entry.first] = ancestors({entry.first}, 20);
}

std::vector<std::pair<std::string, int>> WordNetClimber::synsetsOf(
    const std::vector<std::string>& forms) const {
  std::string values;
  for (const std::string& f : forms) values += " " + detail::stringLiteral(f) + "@en";
  const std::string g = detail::iriRef(graph_);
  const auto t =
      select_("SELECT DISTINCT ?s WHERE { VALUES ?l {" + values + " } GRAPH " + g + " { ?s " +
              skos("prefLabel") + "|" + skos("altLabel") + " ?l } } ORDER BY ?s");
  // The sense order of a lemma with several senses (index.noun): rdf:_1 is the most frequent.
  const auto ranks = select_(
      "SELECT ?p ?s WHERE { VALUES ?l {" + values + " } GRAPH " + g +
      " { ?w <http://www.w3.org/2000/01/rdf-schema#label> ?l ; ?p ?s FILTER(STRSTARTS(STR(?p), "
      "\"http://www.w3.org/1999/02/22-rdf-syntax-ns#_\")) } }");
  std::map<std::string, int> rank;
  for (const auto& r : ranks.rows) {
    const std::string& p = cellOf(ranks, r, "p");
    const int k = std::atoi(p.c_str() + p.rfind('_') + 1);
    auto [it, fresh] = rank.emplace(cellOf(ranks, r, "s"), k);
    if (!fresh) it->second = std::min(it->second, k);
  }
  std::vector<std::pair<std::string, int>> out;
  for (const auto& r : t.rows) {
    const std::string& s = cellOf(t, r, "s");
    const auto it = rank.find(s);
    out.emplace_back(s, it == rank.end() ? 1 : it->second);
  }
  return out;
}

bool WordNetClimber::isNoun(std::string_view phrase) const {
  const std::string key(phrase);
  if (const auto it = nounCache_.find(key); it != nounCache_.end()) return it->second;
  // Morphy applies to the last word of a phrase ("tennis balls").
  const std::size_t sp = key.rfind(' ');
  std::vector<std::string> forms;
  for (const std::string& f : nounForms(sp == std::string::npos ? key : key.substr(sp + 1)))
    forms.push_back(sp == std::string::npos ? f : key.substr(0, sp + 1) + f);
  const bool noun = !synsetsOf(forms).empty();
  nounCache_[key] = noun;
  return noun;
}

std::map<std::string, WordNetClimber::Reach> WordNetClimber::ancestors(
    const std::vector<std::string>& start, int maxDepth) const {
  std::map<std::string, Reach> reached;
  std::vector<std::string> frontier;
  for (const std::string& s : start)
    if (reached.emplace(s, Reach{0, {}}).second) frontier.push_back(s);
  for (int depth = 1; depth <= maxDepth && !frontier.empty(); ++depth) {
    std::string values;
    for (const std::string& s : frontier) values += " " + detail::iriRef(s);
    const auto t =
        select_("SELECT ?s ?b WHERE { VALUES ?s {" + values + " } GRAPH " + detail::iriRef(graph_) +
                " { ?s " + skos("broader") + " ?b } } ORDER BY ?s ?b");
    std::vector<std::string> next;
    for (const auto& r : t.rows) {
      const std::string& b = cellOf(t, r, "b");
      if (reached.emplace(b, Reach{depth, cellOf(t, r, "s")}).second) next.push_back(b);
    }
    frontier = std::move(next);
  }
  return reached;
}

std::string WordNetClimber::label(const std::string& synset) const {
  if (const auto it = labelCache_.find(synset); it != labelCache_.end()) return it->second;
  const auto t = select_("SELECT ?l WHERE { GRAPH " + detail::iriRef(graph_) + " { " +
                         detail::iriRef(synset) + " " + skos("prefLabel") + " ?l } }");
  std::string l = t.rows.empty() ? synset : cellOf(t, t.rows.front(), "l");
  labelCache_[synset] = l;
  return l;
}

ConceptMatch WordNetClimber::climb(std::string_view mention, const std::set<std::string>* allowed,
                                   int maxDepth) const {
  ConceptMatch out;
  out.mention = std::string(mention);
  out.via = "none";
  // The head of the phrase: its longest suffix that is a noun ("ripe tangerine" -> "tangerine").
  std::vector<std::string> words;
  {
    std::istringstream in{lowerCase(mention)};
    for (std::string w; in >> w;) words.push_back(w);
  }
  std::vector<std::pair<std::string, int>> senses;  // synset, sense rank
  for (std::size_t from = 0; from < words.size() && senses.empty(); ++from) {
    std::string prefix;
    for (std::size_t k = from; k + 1 < words.size(); ++k) prefix += words[k] + " ";
    std::vector<std::string> forms;
    for (const std::string& f : nounForms(words.back())) forms.push_back(prefix + f);
    senses = synsetsOf(forms);
  }
  if (senses.empty()) return out;

  // The cost of a sense: links up to the common ancestor, links down from it, and its rank
  // among the lemma's senses less one (the hammer that strikes is the hand tool, sense 2,
  // rather than a gunlock's, sense 1, when that needs two links more); ties: the more
  // frequent sense, then fewer links up.
  struct Best {
    int cost = 1 << 20, rank = 1 << 20, up = 1 << 20, down = 1 << 20;
    std::string sense, common, mapped;
  } best;
  for (const auto& [sense, rank] : senses) {
    const auto mine = ancestors({sense}, maxDepth);
    for (const auto& [synset, theirs] : mappedAncestors_) {
      if (allowed != nullptr && allowed->count(mapped_.at(synset)) == 0) continue;
      for (const auto& [node, reach] : mine) {
        const auto t = theirs.find(node);
        if (t == theirs.end()) continue;
        const int up = reach.depth, down = t->second.depth, cost = up + down + rank - 1;
        if (std::tie(cost, rank, up, down) < std::tie(best.cost, best.rank, best.up, best.down))
          best = {cost, rank, up, down, sense, node, synset};
      }
    }
  }
  if (best.mapped.empty()) return out;
  // How similar the two are (Wu-Palmer): a common ancestor near the root is no match.
  const std::string entity = std::string(kWordNetNamespace) + "n00001740";
  auto depth = [&](const std::string& synset) {
    const auto a = ancestors({synset}, 40);
    const auto it = a.find(entity);
    return it == a.end() ? 1 : it->second.depth + 1;
  };
  const double similarity = 2.0 * depth(best.common) / (depth(best.sense) + depth(best.mapped));
  if (similarity < minSimilarity_) {
    out.route = "nearest: " + label(best.sense) + " > ... " + label(best.common) + " ... < " +
                label(best.mapped) + ", similarity " + std::to_string(similarity).substr(0, 4) +
                " below " + std::to_string(minSimilarity_).substr(0, 4);
    return out;
  }
  out.heard = best.sense;
  out.matched = mapped_.at(best.mapped);
  out.via = "wordnet";
  // The path: heard up to the common ancestor, then down to the mapped synset, as the
  // skos:broader triples that hold.
  const std::string broader = std::string(kSkosNamespace) + "broader";
  const auto mine = ancestors({best.sense}, best.up);
  std::vector<std::string> upChain{best.common};
  for (std::string n = best.common; n != best.sense;) {
    n = mine.at(n).from;
    upChain.push_back(n);
  }
  std::reverse(upChain.begin(), upChain.end());  // heard ... common
  std::vector<std::string> downChain;            // the child of common ... mapped
  const auto& theirs = mappedAncestors_.at(best.mapped);
  for (std::string n = best.common; n != best.mapped;) {
    n = theirs.at(n).from;
    downChain.push_back(n);
  }
  for (std::size_t k = 0; k + 1 < upChain.size(); ++k)
    out.path.push_back({upChain[k], broader, upChain[k + 1]});
  for (std::size_t k = 0; k < downChain.size(); ++k)
    out.path.push_back({downChain[k], broader, k == 0 ? best.common : downChain[k - 1]});
  for (std::size_t k = 0; k < upChain.size(); ++k)
    out.route += (k == 0 ? "" : " > ") + label(upChain[k]);
  for (const std::string& n : downChain) out.route += " < " + label(n);
  const std::size_t cut = out.matched.find_last_of("#/");
  out.route += " (" + out.matched.substr(cut == std::string::npos ? 0 : cut + 1) + "; similarity " +
               std::to_string(similarity).substr(0, 4) + ")";
  return out;
}

}  // namespace rkg::executor::specify
