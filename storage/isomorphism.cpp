// SPDX-License-Identifier: MIT
// Isomorphism by colour refinement of blank nodes, with backtracking over ties.
#include "storage/isomorphism.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <unordered_map>

namespace rkg::storage {

namespace {

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  return h * 0xff51afd7ed558ccdULL;
}

std::uint64_t termHash(const Term& t) {
  std::uint64_t h = std::hash<std::string>{}(t.value);
  h = mix(h, std::hash<std::string>{}(t.datatype));
  h = mix(h, std::hash<std::string>{}(t.lang));
  return mix(h, static_cast<std::uint64_t>(t.kind));
}

void normalise(std::vector<TermQuad>& v) {
  for (auto& q : v) {
    auto lowerLang = [](Term& t) {
      for (auto& c : t.lang) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    };
    lowerLang(q.object);
  }
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

/// One side of the comparison: its blank nodes numbered, quads in terms of those numbers.
struct Side {
  std::vector<TermQuad> ground;         // quads without blank nodes
  std::vector<std::array<long, 4>> bq;  // per blank quad: blank index or -1 per position
  std::vector<std::array<std::uint64_t, 4>> bqHash;  // hash of ground terms per position
  std::vector<const TermQuad*> blankQuads;
  std::vector<std::string> labels;

  explicit Side(const std::vector<TermQuad>& quads) {
    std::unordered_map<std::string, long> index;
    for (const auto& q : quads) {
      const Term* ts[4] = {&q.subject, &q.predicate, &q.object, &q.graph};
      bool hasBlank = false;
      for (auto* t : ts) hasBlank |= t->isBlank() && !t->value.empty();
      if (!hasBlank) {
        ground.push_back(q);
        continue;
      }
      std::array<long, 4> ids{};
      std::array<std::uint64_t, 4> hs{};
      for (int i = 0; i < 4; ++i) {
        if (ts[i]->isBlank() && !ts[i]->value.empty()) {
          auto [it, added] = index.emplace(ts[i]->value, static_cast<long>(labels.size()));
          if (added) labels.push_back(ts[i]->value);
          ids[i] = it->second;
          hs[i] = 0;
        } else {
          ids[i] = -1;
          hs[i] = termHash(*ts[i]);
        }
      }
      bq.push_back(ids);
      bqHash.push_back(hs);
      blankQuads.push_back(&q);
    }
  }

  /// One round of colour refinement.
  std::vector<std::uint64_t> refine(const std::vector<std::uint64_t>& colour) const {
    std::vector<std::vector<std::uint64_t>> sig(labels.size());
    for (size_t k = 0; k < bq.size(); ++k) {
      for (int i = 0; i < 4; ++i) {
        if (bq[k][i] < 0) continue;
        std::uint64_t h = mix(0x1234, static_cast<std::uint64_t>(i));
        for (int j = 0; j < 4; ++j)
          h = mix(h,
                  bq[k][j] < 0 ? bqHash[k][j] : (j == i ? 0xabcdefULL : colour[bq[k][j]] ^ 0x5555));
        sig[bq[k][i]].push_back(h);
      }
    }
    std::vector<std::uint64_t> out(labels.size());
    for (size_t b = 0; b < labels.size(); ++b) {
      std::sort(sig[b].begin(), sig[b].end());
      std::uint64_t h = colour[b];
      for (auto s : sig[b]) h = mix(h, s);
      out[b] = h;
    }
    return out;
  }
};

size_t distinctCount(const std::vector<std::uint64_t>& c) {
  return std::set<std::uint64_t>(c.begin(), c.end()).size();
}

void stabilise(const Side& a, const Side& b, std::vector<std::uint64_t>& ca,
               std::vector<std::uint64_t>& cb) {
  for (size_t round = 0; round < a.labels.size() + 2; ++round) {
    auto na = a.refine(ca), nb = b.refine(cb);
    size_t before = distinctCount(ca) + distinctCount(cb);
    ca = std::move(na);
    cb = std::move(nb);
    if (distinctCount(ca) + distinctCount(cb) == before && round > 0) break;
  }
}

bool verify(const Side& a, const Side& b, const std::vector<long>& map) {
  std::set<std::array<std::uint64_t, 8>> bs;
  auto key = [](const Side& s, size_t k, const std::vector<long>* m) {
    std::array<std::uint64_t, 8> r{};
    for (int i = 0; i < 4; ++i) {
      long id = s.bq[k][i];
      r[2 * i] = id < 0 ? 0 : 1;
      r[2 * i + 1] = id < 0 ? s.bqHash[k][i] : static_cast<std::uint64_t>(m ? (*m)[id] : id);
    }
    return r;
  };
  for (size_t k = 0; k < b.bq.size(); ++k) bs.insert(key(b, k, nullptr));
  for (size_t k = 0; k < a.bq.size(); ++k)
    if (!bs.count(key(a, k, &map))) return false;
  return true;
}

bool search(const Side& a, const Side& b, std::vector<std::uint64_t> ca,
            std::vector<std::uint64_t> cb, int depth) {
  stabilise(a, b, ca, cb);
  std::map<std::uint64_t, std::vector<long>> ga, gb;
  for (size_t i = 0; i < ca.size(); ++i) ga[ca[i]].push_back(static_cast<long>(i));
  for (size_t i = 0; i < cb.size(); ++i) gb[cb[i]].push_back(static_cast<long>(i));
  if (ga.size() != gb.size()) return false;
  for (auto& [c, v] : ga)
    if (!gb.count(c) || gb[c].size() != v.size()) return false;
  // Pick the smallest non-singleton class; if none, the mapping is determined.
  const std::vector<long>* pick = nullptr;
  std::uint64_t pickColour = 0;
  for (auto& [c, v] : ga)
    if (v.size() > 1 && (!pick || v.size() < pick->size())) pick = &v, pickColour = c;
  if (!pick) {
    std::vector<long> map(ca.size());
    for (auto& [c, v] : ga) map[v[0]] = gb[c][0];
    return verify(a, b, map);
  }
  if (depth > 64) return false;
  long x = (*pick)[0];
  for (long y : gb[pickColour]) {
    auto na = ca, nb = cb;
    std::uint64_t fresh = mix(pickColour, 0x77777ULL + static_cast<std::uint64_t>(depth));
    na[x] = fresh;
    nb[y] = fresh;
    if (search(a, b, na, nb, depth + 1)) return true;
  }
  return false;
}

}  // namespace

bool isomorphic(std::vector<TermQuad> qa, std::vector<TermQuad> qb, std::string* why) {
  normalise(qa);
  normalise(qb);
  Side a(qa), b(qb);
  auto fail = [&](std::string msg) {
    if (why) *why = std::move(msg);
    return false;
  };
  if (qa.size() != qb.size())
    return fail("different sizes: " + std::to_string(qa.size()) + " vs " +
                std::to_string(qb.size()));
  if (a.ground != b.ground) {
    for (const auto& q : a.ground)
      if (!std::binary_search(b.ground.begin(), b.ground.end(), q))
        return fail("only in first: " + toNTriples(q.subject) + " " + toNTriples(q.predicate) +
                    " " + toNTriples(q.object) + " " + toNTriples(q.graph));
    for (const auto& q : b.ground)
      if (!std::binary_search(a.ground.begin(), a.ground.end(), q))
        return fail("only in second: " + toNTriples(q.subject) + " " + toNTriples(q.predicate) +
                    " " + toNTriples(q.object) + " " + toNTriples(q.graph));
  }
  if (a.labels.size() != b.labels.size() || a.bq.size() != b.bq.size())
    return fail("different numbers of blank nodes or blank-node quads");
  if (a.labels.empty()) return true;
  std::vector<std::uint64_t> ca(a.labels.size(), 1), cb(b.labels.size(), 1);
  if (!search(a, b, ca, cb, 0)) return fail("no blank-node bijection maps one onto the other");
  return true;
}

}  // namespace rkg::storage
