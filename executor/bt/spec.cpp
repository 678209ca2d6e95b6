// SPDX-License-Identifier: MIT
// The printed form of tree descriptions.
#include "executor/bt/spec.h"

#include <string_view>
#include <utility>

#include "executor/bt/errors.h"

namespace rkg::executor::bt {
namespace {

void appendQuoted(std::string& out, std::string_view s) {
  const bool plain = !s.empty() && s.find_first_of(" \t\n()\"=\\") == std::string_view::npos;
  if (plain) {
    out += s;
    return;
  }
  out += '"';
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  out += '"';
}

void appendSpec(std::string& out, const NodeSpec& spec) {
  out += '(';
  appendQuoted(out, spec.type);
  if (!spec.name.empty()) {
    out += ' ';
    appendQuoted(out, spec.name);
  }
  for (const auto& [key, value] : spec.params.entries()) {
    out += ' ';
    appendQuoted(out, key);
    out += '=';
    appendQuoted(out, value);
  }
  for (const NodeSpec& child : spec.children) {
    out += ' ';
    appendSpec(out, child);
  }
  out += ')';
}

}  // namespace

std::string depthLimitMessage(const TreeLimits& limits) {
  return "the tree is deeper than max-tree-depth " + std::to_string(limits.maxDepth);
}

std::string nodeLimitMessage(const TreeLimits& limits) {
  return "the tree has more nodes than max-tree-nodes " + std::to_string(limits.maxNodes);
}

void checkLimits(const NodeSpec& spec, const TreeLimits& limits) {
  std::vector<std::pair<const NodeSpec*, std::size_t>> stack{{&spec, 1}};
  std::size_t nodes = 0;
  while (!stack.empty()) {
    auto [node, depth] = stack.back();
    stack.pop_back();
    if (depth > limits.maxDepth) throw TreeLimitExceeded(depthLimitMessage(limits));
    if (++nodes > limits.maxNodes) throw TreeLimitExceeded(nodeLimitMessage(limits));
    for (const NodeSpec& child : node->children) stack.emplace_back(&child, depth + 1);
  }
}

std::string toString(const NodeSpec& spec) {
  std::string out;
  appendSpec(out, spec);
  return out;
}

}  // namespace rkg::executor::bt
