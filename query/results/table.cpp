// SPDX-License-Identifier: MIT
// Materialised query results.
#include "query/results/table.h"

namespace rkg::query::results {

int ResultTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < variables.size(); ++i)
    if (variables[i] == name) return static_cast<int>(i);
  return -1;
}

std::string describeRow(const ResultTable& table, const ResultRow& row) {
  std::string out = "{";
  for (std::size_t i = 0; i < table.variables.size(); ++i) {
    if (i) out += ' ';
    out += '?';
    out += table.variables[i];
    out += '=';
    if (i < row.size() && row[i])
      storage::appendNTriples(out, row[i]->view());
    else
      out += "UNDEF";
  }
  out += '}';
  return out;
}

}  // namespace rkg::query::results
