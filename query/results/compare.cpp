// SPDX-License-Identifier: MIT
// Result comparison: bags or sequences of solutions, blank nodes matched by isomorphism.
//
// Terms are interned into one dictionary shared by both tables; blank nodes get per-table
// indices. Rows are first compared with every blank node replaced by a wildcard (that settles
// every row without blank nodes and most differences). The rows that hold blank nodes are then
// matched by a backtracking search for a bijection of labels, pruned by colour refinement:
// each blank node is coloured by the rows it occurs in, refined with its neighbours' colours
// until stable (as in graph-isomorphism tests); only rows and blank nodes of equal colour can
// correspond, and a colour histogram that differs between the tables proves the difference.
#include "query/results/compare.h"

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <unordered_map>

namespace rkg::query::results {

namespace {

namespace vocab = storage::vocab;
using storage::TermKind;

// ---------------------------------------------------------------------------------------------
// Numeric values

bool isIntegerType(std::string_view dt) {
  if (dt.substr(0, vocab::kXsd.size()) != vocab::kXsd) return false;
  std::string_view local = dt.substr(vocab::kXsd.size());
  static constexpr std::string_view kTypes[] = {"integer",
                                                "nonPositiveInteger",
                                                "negativeInteger",
                                                "long",
                                                "int",
                                                "short",
                                                "byte",
                                                "nonNegativeInteger",
                                                "unsignedLong",
                                                "unsignedInt",
                                                "unsignedShort",
                                                "unsignedByte",
                                                "positiveInteger"};
  return std::find(std::begin(kTypes), std::end(kTypes), local) != std::end(kTypes);
}

bool allDigits(std::string_view s) {
  return std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::string_view stripSign(std::string_view s, bool& negative) {
  negative = false;
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) {
    negative = s[0] == '-';
    s.remove_prefix(1);
  }
  return s;
}

/// Canonical decimal text of an xsd:integer or xsd:decimal lexical form.
std::optional<std::string> canonicalDecimal(std::string_view s, bool allowFraction) {
  bool negative;
  s = stripSign(s, negative);
  std::size_t dot = s.find('.');
  std::string_view intPart = s.substr(0, dot);
  std::string_view frac = dot == std::string_view::npos ? std::string_view() : s.substr(dot + 1);
  if (dot != std::string_view::npos && !allowFraction) return std::nullopt;
  if ((intPart.empty() && frac.empty()) || !allDigits(intPart) || !allDigits(frac))
    return std::nullopt;
  while (!intPart.empty() && intPart.front() == '0') intPart.remove_prefix(1);
  while (!frac.empty() && frac.back() == '0') frac.remove_suffix(1);
  if (intPart.empty() && frac.empty()) return std::string("0");
  std::string out = negative ? "-" : "";
  out += intPart.empty() ? std::string_view("0") : intPart;
  if (!frac.empty()) {
    out += '.';
    out += frac;
  }
  return out;
}

/// Canonical text of an xsd:double / xsd:float value.
std::optional<std::string> canonicalFloating(std::string_view s, bool isFloat) {
  if (s == "NaN") return std::string("NaN");
  if (s == "INF" || s == "+INF") return std::string("INF");
  if (s == "-INF") return std::string("-INF");
  // XSD: sign? (digits ('.' digits?)? | '.' digits) ([eE] sign? digits)?
  bool negative;
  std::string_view body = stripSign(s, negative);
  std::size_t e = body.find_first_of("eE");
  std::string_view mantissa = body.substr(0, e);
  if (e != std::string_view::npos) {
    bool expNeg;
    std::string_view exp = stripSign(body.substr(e + 1), expNeg);
    if (exp.empty() || !allDigits(exp)) return std::nullopt;
  }
  std::size_t dot = mantissa.find('.');
  std::string_view ip = mantissa.substr(0, dot);
  std::string_view fp =
      dot == std::string_view::npos ? std::string_view() : mantissa.substr(dot + 1);
  if ((ip.empty() && fp.empty()) || !allDigits(ip) || !allDigits(fp)) return std::nullopt;
  std::string text(s);
  double v = std::strtod(text.c_str(), nullptr);
  if (isFloat) v = static_cast<double>(static_cast<float>(v));
  if (std::isinf(v)) return std::string(v < 0 ? "-INF" : "INF");
  if (v == 0) return std::string("0");
  char buf[40];
  std::snprintf(buf, sizeof buf, isFloat ? "%.9g" : "%.17g", v);
  return std::string(buf);
}

/// The datatype and canonical value of a numeric literal, if it is one. Only the lexical
/// form is normalized ("01" and "1", "1.0e6" and "1.0E6"): the datatype stays as written, so
/// xsd:int 1 and xsd:integer 1 remain different terms.
std::optional<std::pair<std::string_view, std::string>> numericValue(const Term& t) {
  if (!t.isLiteral() || !t.lang.empty()) return std::nullopt;
  std::optional<std::string> v;
  std::string_view family;
  if (isIntegerType(t.datatype)) {
    v = canonicalDecimal(t.value, false);
    family = t.datatype;
  } else if (t.datatype == vocab::kXsdDecimal) {
    v = canonicalDecimal(t.value, true);
    family = vocab::kXsdDecimal;
  } else if (t.datatype == vocab::kXsdDouble) {
    v = canonicalFloating(t.value, false);
    family = vocab::kXsdDouble;
  } else if (t.datatype == "http://www.w3.org/2001/XMLSchema#float") {
    v = canonicalFloating(t.value, true);
    family = "http://www.w3.org/2001/XMLSchema#float";
  }
  if (!v) return std::nullopt;
  return std::make_pair(family, std::move(*v));
}

// ---------------------------------------------------------------------------------------------
// Interning

using Cell = std::int32_t;  // 0 unbound, > 0 term id, < 0 blank node -(index + 1)
constexpr Cell kBlankMark = INT32_MIN;

struct Dictionary {
  std::unordered_map<std::string, Cell> ids;
  Cell intern(std::string key) {
    auto [it, inserted] = ids.emplace(std::move(key), static_cast<Cell>(ids.size() + 1));
    return it->second;
  }
};

std::string termKey(const Term& t, const CompareOptions& options) {
  std::string key;
  key += static_cast<char>('0' + static_cast<int>(t.kind));
  if (t.isLiteral()) {
    std::string_view datatype = t.datatype.empty()
                                    ? (t.lang.empty() ? vocab::kXsdString : vocab::kRdfLangString)
                                    : std::string_view(t.datatype);
    std::optional<std::pair<std::string_view, std::string>> num;
    if (options.numericByValue) num = numericValue(t);
    if (num) {
      key += num->second;
      datatype = num->first;
    } else {
      key += t.value;
    }
    key += '\0';
    key += datatype;
    key += '\0';
    for (char c : t.lang) key += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  } else {
    key += t.value;
  }
  return key;
}

struct Side {
  const ResultTable* table = nullptr;
  std::vector<int> columns;  ///< expected column i -> this table's column
  std::vector<std::vector<Cell>> rows;
  std::unordered_map<std::string, Cell> blankIds;
  std::size_t blankCount = 0;
  bool hasBlanks = false;
};

void encode(Side& side, Dictionary& dict, const CompareOptions& options) {
  const ResultTable& t = *side.table;
  side.rows.resize(t.rows.size());
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    std::vector<Cell>& cells = side.rows[r];
    cells.resize(side.columns.size());
    for (std::size_t c = 0; c < side.columns.size(); ++c) {
      std::size_t col = static_cast<std::size_t>(side.columns[c]);
      const auto& v = col < t.rows[r].size() ? t.rows[r][col] : std::optional<Term>();
      if (!v) {
        cells[c] = 0;
      } else if (v->isBlank()) {
        auto [it, inserted] = side.blankIds.emplace(v->value, 0);
        if (inserted) it->second = -static_cast<Cell>(++side.blankCount);
        cells[c] = it->second;
        side.hasBlanks = true;
      } else {
        cells[c] = dict.intern(termKey(*v, options));
      }
    }
  }
}

std::vector<Cell> signature(const std::vector<Cell>& row) {
  std::vector<Cell> s(row);
  for (Cell& c : s)
    if (c < 0) c = kBlankMark;
  return s;
}

inline std::size_t blankIndex(Cell c) { return static_cast<std::size_t>(-c) - 1; }

// ---------------------------------------------------------------------------------------------
// Hashing for colours

inline std::uint64_t mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
inline std::uint64_t combine(std::uint64_t h, std::uint64_t v) { return mix(h ^ mix(v)); }

std::uint64_t hashSorted(std::vector<std::uint64_t>& v) {
  std::sort(v.begin(), v.end());
  std::uint64_t h = mix(v.size());
  for (std::uint64_t x : v) h = combine(h, x);
  return h;
}

/// Rows holding blank nodes, with identical rows merged (their count kept).
struct BlankRows {
  std::vector<std::vector<Cell>> rows;
  std::vector<std::size_t> counts;
  std::vector<std::size_t> sourceRow;  ///< a row index in the table, for messages
  std::vector<std::uint64_t> sigHash;  ///< hash of (wildcard signature, count)
  std::vector<std::uint64_t> colour;   ///< per blank node
  std::vector<std::uint64_t> rowKey;   ///< signature with the colours of its blank nodes
  /// Per blank node: (row, column) of each occurrence.
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> occurrences;
};

BlankRows collectBlankRows(const Side& side) {
  BlankRows b;
  std::map<std::vector<Cell>, std::size_t> index;
  for (std::size_t r = 0; r < side.rows.size(); ++r) {
    const auto& row = side.rows[r];
    if (std::none_of(row.begin(), row.end(), [](Cell c) { return c < 0; })) continue;
    auto [it, inserted] = index.emplace(row, b.rows.size());
    if (inserted) {
      b.rows.push_back(row);
      b.counts.push_back(1);
      b.sourceRow.push_back(r);
    } else {
      ++b.counts[it->second];
    }
  }
  b.occurrences.resize(side.blankCount);
  b.sigHash.resize(b.rows.size());
  for (std::size_t r = 0; r < b.rows.size(); ++r) {
    std::uint64_t h = mix(b.counts[r]);
    for (std::size_t c = 0; c < b.rows[r].size(); ++c) {
      Cell cell = b.rows[r][c];
      h = combine(
          h, static_cast<std::uint64_t>(static_cast<std::uint32_t>(cell < 0 ? kBlankMark : cell)));
      if (cell < 0)
        b.occurrences[blankIndex(cell)].emplace_back(static_cast<std::uint32_t>(r),
                                                     static_cast<std::uint32_t>(c));
    }
    b.sigHash[r] = h;
  }
  return b;
}

/// The key of row r given the current colours: its signature plus, per column, the colour
/// of the blank node there.
std::uint64_t rowKey(const BlankRows& b, std::size_t r) {
  std::uint64_t h = b.sigHash[r];
  for (std::size_t c = 0; c < b.rows[r].size(); ++c) {
    Cell cell = b.rows[r][c];
    h = combine(h, cell < 0 ? b.colour[blankIndex(cell)] : 0x5bd1e995ull * (c + 1));
  }
  return h;
}

void refineOnce(BlankRows& b) {
  std::vector<std::uint64_t> keys(b.rows.size());
  for (std::size_t r = 0; r < b.rows.size(); ++r) keys[r] = rowKey(b, r);
  std::vector<std::uint64_t> next(b.colour.size());
  std::vector<std::uint64_t> occ;
  for (std::size_t n = 0; n < b.colour.size(); ++n) {
    occ.clear();
    for (auto [r, c] : b.occurrences[n]) occ.push_back(combine(keys[r], c));
    next[n] = combine(b.colour[n], hashSorted(occ));
  }
  b.colour = std::move(next);
}

std::size_t distinctCount(std::vector<std::uint64_t> v) {
  std::sort(v.begin(), v.end());
  return static_cast<std::size_t>(std::unique(v.begin(), v.end()) - v.begin());
}

bool sameHistogram(std::vector<std::uint64_t> a, std::vector<std::uint64_t> b) {
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  return a == b;
}

// ---------------------------------------------------------------------------------------------
// Backtracking

struct Matcher {
  const BlankRows& e;
  const BlankRows& a;
  std::vector<std::vector<std::size_t>> candidates;  ///< per expected row
  std::vector<std::size_t> order;                    ///< expected rows in search order
  std::vector<Cell> e2a, a2e;                        ///< blank index -> other side's + 1, 0 unset
  std::vector<bool> used;                            ///< actual rows taken
  std::vector<std::size_t> trail;                    ///< expected blank indices assigned
  std::size_t budget;
  bool exhausted = false;

  Matcher(const BlankRows& expected, const BlankRows& actual, std::size_t budget)
      : e(expected), a(actual), budget(budget) {
    e2a.assign(e.occurrences.size(), 0);
    a2e.assign(a.occurrences.size(), 0);
    used.assign(a.rows.size(), false);
  }

  /// Tries to map expected row er onto actual row ar; on failure undoes its own changes.
  bool tryAssign(std::size_t er, std::size_t ar) {
    std::size_t mark = trail.size();
    const auto& erow = e.rows[er];
    const auto& arow = a.rows[ar];
    for (std::size_t c = 0; c < erow.size(); ++c) {
      if (erow[c] >= 0) continue;  // equal by candidate construction
      std::size_t eb = blankIndex(erow[c]);
      std::size_t ab = blankIndex(arow[c]);
      if (e2a[eb] == 0 && a2e[ab] == 0) {
        e2a[eb] = static_cast<Cell>(ab + 1);
        a2e[ab] = static_cast<Cell>(eb + 1);
        trail.push_back(eb);
      } else if (e2a[eb] != static_cast<Cell>(ab + 1)) {
        undo(mark);
        return false;
      }
    }
    return true;
  }

  void undo(std::size_t mark) {
    while (trail.size() > mark) {
      std::size_t eb = trail.back();
      trail.pop_back();
      a2e[static_cast<std::size_t>(e2a[eb] - 1)] = 0;
      e2a[eb] = 0;
    }
  }

  bool search(std::size_t depth) {
    if (depth == order.size()) return true;
    std::size_t er = order[depth];
    for (std::size_t ar : candidates[er]) {
      if (used[ar]) continue;
      if (budget == 0) {
        exhausted = true;
        return false;
      }
      --budget;
      std::size_t mark = trail.size();
      if (!tryAssign(er, ar)) continue;
      used[ar] = true;
      if (search(depth + 1)) return true;
      used[ar] = false;
      undo(mark);
      if (exhausted) return false;
    }
    return false;
  }
};

/// Search order: rows of the smallest candidate groups first, then rows that share blank
/// nodes with rows already placed (so that their mapping is mostly forced).
std::vector<std::size_t> searchOrder(const BlankRows& e,
                                     const std::vector<std::vector<std::size_t>>& candidates) {
  std::size_t n = e.rows.size();
  std::vector<std::size_t> byGroup(n);
  for (std::size_t i = 0; i < n; ++i) byGroup[i] = i;
  std::stable_sort(byGroup.begin(), byGroup.end(), [&](std::size_t x, std::size_t y) {
    return candidates[x].size() < candidates[y].size();
  });
  std::vector<bool> placed(n, false), blankSeen(e.occurrences.size(), false);
  std::vector<std::size_t> order;
  order.reserve(n);
  std::vector<std::size_t> queue;
  for (std::size_t seed : byGroup) {
    if (placed[seed]) continue;
    queue.assign(1, seed);
    placed[seed] = true;
    for (std::size_t qi = 0; qi < queue.size(); ++qi) {
      std::size_t r = queue[qi];
      order.push_back(r);
      for (Cell cell : e.rows[r]) {
        if (cell >= 0) continue;
        std::size_t bn = blankIndex(cell);
        if (blankSeen[bn]) continue;
        blankSeen[bn] = true;
        for (auto [r2, c2] : e.occurrences[bn]) {
          (void)c2;
          if (!placed[r2]) {
            placed[r2] = true;
            queue.push_back(r2);
          }
        }
      }
    }
  }
  return order;
}

void setWhy(std::string* why, std::string message) {
  if (why) *why = std::move(message);
}

bool compareVariables(const ResultTable& expected, const ResultTable& actual, Side& es, Side& as,
                      std::string* why) {
  auto list = [](const std::vector<std::string>& vars) {
    std::string s;
    for (const auto& v : vars) s += (s.empty() ? "?" : " ?") + v;
    return s.empty() ? std::string("(none)") : s;
  };
  bool same = expected.variables.size() == actual.variables.size();
  for (std::size_t i = 0; same && i < expected.variables.size(); ++i) {
    int col = actual.column(expected.variables[i]);
    if (col < 0) same = false;
    es.columns.push_back(static_cast<int>(i));
    as.columns.push_back(col);
  }
  if (!same) {
    setWhy(why, "variables differ: expected " + list(expected.variables) + ", actual " +
                    list(actual.variables));
    return false;
  }
  return true;
}

bool compareOrdered(const Side& es, const Side& as, std::string* why) {
  std::vector<Cell> e2a(es.blankCount, 0), a2e(as.blankCount, 0);
  for (std::size_t r = 0; r < es.rows.size(); ++r) {
    const auto& er = es.rows[r];
    const auto& ar = as.rows[r];
    for (std::size_t c = 0; c < er.size(); ++c) {
      bool ok;
      if (er[c] < 0 && ar[c] < 0) {
        std::size_t eb = blankIndex(er[c]), ab = blankIndex(ar[c]);
        if (e2a[eb] == 0 && a2e[ab] == 0) {
          e2a[eb] = static_cast<Cell>(ab + 1);
          a2e[ab] = static_cast<Cell>(eb + 1);
          ok = true;
        } else {
          ok = e2a[eb] == static_cast<Cell>(ab + 1);
        }
      } else {
        ok = er[c] == ar[c];
      }
      if (!ok) {
        std::string detail =
            er[c] < 0 && ar[c] < 0
                ? " (blank nodes that cannot correspond: ?" + es.table->variables[c] + ")"
                : " (differs at ?" + es.table->variables[c] + ")";
        setWhy(why, "solution " + std::to_string(r + 1) + ": expected " +
                        describeRow(*es.table, es.table->rows[r]) + ", actual " +
                        describeRow(*as.table, as.table->rows[r]) + detail);
        return false;
      }
    }
  }
  return true;
}

bool compareBags(const Side& es, const Side& as, const CompareOptions& options, std::string* why) {
  // 1. Rows with blank nodes as wildcards, as multisets.
  std::map<std::vector<Cell>, long> balance;
  for (const auto& r : es.rows) ++balance[signature(r)];
  for (const auto& r : as.rows) --balance[signature(r)];
  for (const auto& [sig, n] : balance) {
    if (n == 0) continue;
    const Side& s = n > 0 ? es : as;
    for (std::size_t r = 0; r < s.rows.size(); ++r) {
      if (signature(s.rows[r]) != sig) continue;
      bool blanks = std::any_of(sig.begin(), sig.end(), [](Cell c) { return c == kBlankMark; });
      std::string row = describeRow(*s.table, s.table->rows[r]);
      long count = n > 0 ? n : -n;
      std::string times = count > 1 ? " (" + std::to_string(count) + " more times)" : "";
      setWhy(why, n > 0 ? "expected solution missing from actual" + times + ": " + row
                        : "unexpected solution in actual" + times + ": " + row);
      (void)blanks;
      return false;
    }
  }
  if (!es.hasBlanks && !as.hasBlanks) return true;

  // 2. The rows with blank nodes: colour refinement, then a backtracking search.
  BlankRows e = collectBlankRows(es);
  BlankRows a = collectBlankRows(as);
  if (e.rows.size() != a.rows.size() || e.occurrences.size() != a.occurrences.size()) {
    setWhy(why, "blank nodes differ: expected " + std::to_string(e.occurrences.size()) +
                    " distinct blank nodes in " + std::to_string(e.rows.size()) +
                    " distinct solutions, actual " + std::to_string(a.occurrences.size()) + " in " +
                    std::to_string(a.rows.size()));
    return false;
  }
  e.colour.assign(e.occurrences.size(), 1);
  a.colour.assign(a.occurrences.size(), 1);
  std::size_t classes = 1;
  for (std::size_t round = 0; round <= e.occurrences.size(); ++round) {
    refineOnce(e);
    refineOnce(a);
    if (!sameHistogram(e.colour, a.colour)) {
      setWhy(why,
             "no bijection of blank-node labels makes the solutions equal (the blank nodes "
             "occur in different patterns of solutions)");
      return false;
    }
    std::size_t now = distinctCount(e.colour);
    if (now == classes && round > 0) break;
    classes = now;
  }

  // 3. Candidate actual rows per expected row: equal key (signature and colours).
  e.rowKey.resize(e.rows.size());
  a.rowKey.resize(a.rows.size());
  for (std::size_t r = 0; r < e.rows.size(); ++r) e.rowKey[r] = rowKey(e, r);
  for (std::size_t r = 0; r < a.rows.size(); ++r) a.rowKey[r] = rowKey(a, r);
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> groups;
  for (std::size_t r = 0; r < a.rows.size(); ++r) groups[a.rowKey[r]].push_back(r);
  Matcher m(e, a, options.searchBudget);
  m.candidates.resize(e.rows.size());
  for (std::size_t r = 0; r < e.rows.size(); ++r) {
    auto it = groups.find(e.rowKey[r]);
    // Equal colour histograms make this impossible short of a hash collision.
    if (it == groups.end()) {
      setWhy(why, "no actual solution can correspond to expected " +
                      describeRow(*es.table, es.table->rows[e.sourceRow[r]]));
      return false;
    }
    // Non-blank cells must be equal: the key is a hash, so check them exactly.
    for (std::size_t ar : it->second) {
      bool same = true;
      for (std::size_t c = 0; same && c < e.rows[r].size(); ++c) {
        Cell x = e.rows[r][c], y = a.rows[ar][c];
        same = (x < 0) == (y < 0) && (x < 0 || x == y);
      }
      if (same && e.counts[r] == a.counts[ar]) m.candidates[r].push_back(ar);
    }
    if (m.candidates[r].empty()) {
      setWhy(why, "no actual solution can correspond to expected " +
                      describeRow(*es.table, es.table->rows[e.sourceRow[r]]));
      return false;
    }
  }
  m.order = searchOrder(e, m.candidates);
  if (m.search(0)) return true;
  if (m.exhausted) {
    setWhy(why, "gave up matching blank nodes after " + std::to_string(options.searchBudget) +
                    " trials (the results may still be equivalent)");
  } else {
    setWhy(why, "no bijection of blank-node labels makes the solutions equal");
  }
  return false;
}

}  // namespace

CompareOptions compareOptionsFor(Format expectedFormat, bool ordered) {
  CompareOptions o;
  o.ordered = ordered;
  o.csv = expectedFormat == Format::Csv;
  o.numericByValue = expectedFormat == Format::Tsv;
  return o;
}

ResultTable csvProjection(const ResultTable& table) {
  ResultTable out;
  out.variables = table.variables;
  out.rows.reserve(table.rows.size());
  for (const ResultRow& row : table.rows) {
    ResultRow& r = out.rows.emplace_back();
    r.reserve(row.size());
    for (const auto& v : row) {
      if (!v)
        r.emplace_back();
      else if (v->isBlank())
        r.push_back(Term::blank(v->value));
      else
        r.push_back(Term::literal(v->value));
    }
  }
  return out;
}

bool equivalent(const ResultTable& expected, const ResultTable& actual, bool ordered,
                std::string* why) {
  CompareOptions options;
  options.ordered = ordered;
  return equivalent(expected, actual, options, why);
}

bool equivalent(const ResultTable& expectedIn, const ResultTable& actualIn,
                const CompareOptions& options, std::string* why) {
  std::optional<ResultTable> ep, ap;
  if (options.csv) {
    ep = csvProjection(expectedIn);
    ap = csvProjection(actualIn);
  }
  const ResultTable& expected = ep ? *ep : expectedIn;
  const ResultTable& actual = ap ? *ap : actualIn;

  Side es, as;
  es.table = &expected;
  as.table = &actual;
  if (!compareVariables(expected, actual, es, as, why)) return false;
  if (expected.rows.size() != actual.rows.size()) {
    setWhy(why, "expected " + std::to_string(expected.rows.size()) + " solutions, actual " +
                    std::to_string(actual.rows.size()));
    // Name one solution that is missing or extra, which is usually the useful part.
    std::string detail;
    Dictionary dict;
    encode(es, dict, options);
    encode(as, dict, options);
    if (!compareBags(es, as, options, &detail) && why) *why += "; " + detail;
    return false;
  }
  Dictionary dict;
  encode(es, dict, options);
  encode(as, dict, options);
  bool same = options.ordered ? compareOrdered(es, as, why) : compareBags(es, as, options, why);
  if (same && why) why->clear();
  return same;
}

bool equivalent(const QueryResult& expected, const QueryResult& actual,
                const CompareOptions& options, std::string* why) {
  if (expected.boolean || actual.boolean) {
    if (!expected.boolean || !actual.boolean) {
      setWhy(why, expected.boolean ? "expected a boolean (ASK) answer, actual a table"
                                   : "expected a table, actual a boolean (ASK) answer");
      return false;
    }
    if (*expected.boolean != *actual.boolean) {
      setWhy(why, std::string("expected ") + (*expected.boolean ? "true" : "false") + ", actual " +
                      (*actual.boolean ? "true" : "false"));
      return false;
    }
    if (why) why->clear();
    return true;
  }
  return equivalent(expected.table, actual.table, options, why);
}

}  // namespace rkg::query::results
