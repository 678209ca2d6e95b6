// SPDX-License-Identifier: MIT
// The printed form of tree descriptions.
#include "executor/bt/spec.h"

#include <string_view>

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

std::string toString(const NodeSpec& spec) {
  std::string out;
  appendSpec(out, spec);
  return out;
}

}  // namespace rkg::executor::bt
