// SPDX-License-Identifier: MIT
// Taxonomy look-ups: label matching and breadth-first search over the category graph.
#include "executor/specify/taxonomy.h"

#include <algorithm>
#include <deque>
#include <limits>

#include "executor/specify/context_parser.h"

namespace rkg::executor::specify {

void Taxonomy::addLabel(std::string matched, std::string_view label, bool preferred) {
  const std::string key = lowerCase(label);
  auto it = labels_.find(key);
  // A preferred label wins over a synonym of another matched.
  if (it != labels_.end() && (it->second.second || !preferred)) return;
  labels_[key] = {std::move(matched), preferred};
}

void Taxonomy::addLink(std::string subject, std::string predicate, std::string object) {
  const std::size_t index = links_.size();
  byNode_.emplace(subject, index);
  byNode_.emplace(object, index);
  links_.push_back({std::move(subject), std::move(predicate), std::move(object)});
}

std::vector<std::string> Taxonomy::phrases() const {
  std::vector<std::string> out;
  for (const auto& [label, matched] : labels_) out.push_back(label);
  return out;
}

std::pair<std::string, bool> Taxonomy::lookUp(std::string_view mention) const {
  const auto it = labels_.find(lowerCase(mention));
  if (it == labels_.end()) return {};
  return it->second;
}

ConceptMatch Taxonomy::canonicalize(std::string_view mention, const std::set<std::string>& known,
                                    const std::map<std::string, std::set<std::string>>& cooccurring,
                                    const std::map<std::string, int>& experienceCount,
                                    const std::vector<std::string>& resolved) const {
  ConceptMatch out;
  out.mention = std::string(mention);
  const auto [heard, preferred] = lookUp(mention);
  out.heard = heard;
  if (heard.empty()) {
    out.via = "none";
    return out;
  }
  if (known.count(heard) != 0) {
    out.matched = heard;
    out.via = preferred ? "label" : "altLabel";
    return out;
  }
  // Breadth-first over links in both directions; every node at the smallest distance that is
  // a known concept is a candidate.
  std::map<std::string, std::pair<int, std::size_t>> reached;  // node -> distance, link used
  reached[heard] = {0, std::numeric_limits<std::size_t>::max()};
  std::deque<std::string> queue{heard};
  int found = -1;
  std::vector<std::string> candidates;
  while (!queue.empty()) {
    const std::string node = queue.front();
    queue.pop_front();
    const int d = reached[node].first;
    if (found >= 0 && d >= found) break;
    auto [lo, hi] = byNode_.equal_range(node);
    std::vector<std::size_t> incident;
    for (auto it = lo; it != hi; ++it) incident.push_back(it->second);
    std::sort(incident.begin(), incident.end());
    for (std::size_t li : incident) {
      const TaxonomyStep& l = links_[li];
      const std::string& next = l.subject == node ? l.object : l.subject;
      if (reached.count(next) != 0) continue;
      reached[next] = {d + 1, li};
      if (known.count(next) != 0) {
        found = d + 1;
        candidates.push_back(next);
      } else {
        queue.push_back(next);
      }
    }
  }
  if (candidates.empty()) {
    out.via = "none";
    return out;
  }
  auto cooccurs = [&](const std::string& c) -> std::string {
    const auto it = cooccurring.find(c);
    if (it == cooccurring.end()) return {};
    for (const std::string& r : resolved)
      if (it->second.count(r) != 0) return r;
    return {};
  };
  auto count = [&](const std::string& c) {
    const auto it = experienceCount.find(c);
    return it == experienceCount.end() ? 0 : it->second;
  };
  // The path from `heard` to a reached node, and how many of its links go up (concept to
  // category, narrower to broader): fewer means a more specific common category.
  auto pathTo = [&](const std::string& target) {
    std::vector<TaxonomyStep> path;
    for (std::string node = target; node != heard;) {
      const TaxonomyStep& l = links_[reached[node].second];
      path.push_back(l);
      node = l.subject == node ? l.object : l.subject;
    }
    std::reverse(path.begin(), path.end());
    return path;
  };
  auto upSteps = [&](const std::string& target) {
    int up = 0;
    std::string node = heard;
    for (const TaxonomyStep& l : pathTo(target)) {
      if (l.subject == node) ++up;
      node = l.subject == node ? l.object : l.subject;
    }
    return up;
  };
  std::sort(candidates.begin(), candidates.end(), [&](const std::string& a, const std::string& b) {
    const int ua = upSteps(a), ub = upSteps(b);
    if (ua != ub) return ua < ub;
    const bool ca = !cooccurs(a).empty(), cb = !cooccurs(b).empty();
    if (ca != cb) return ca;
    if (count(a) != count(b)) return count(a) > count(b);
    return a < b;
  });
  out.matched = candidates.front();
  out.via = "taxonomy";
  if (candidates.size() > 1) out.tieBreak = cooccurs(out.matched);
  out.path = pathTo(out.matched);
  return out;
}

}  // namespace rkg::executor::specify
