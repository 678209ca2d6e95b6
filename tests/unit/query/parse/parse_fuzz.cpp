// SPDX-License-Identifier: MIT
// libFuzzer target: any input, parsed as a query and as an update, translated to the algebra
// and printed, must either succeed or throw ParseError; nothing else (crash, hang, leak, UB).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "query/algebra/algebra.h"
#include "query/parse/parser.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  using namespace rkg::query;
  try {
    auto q = algebra::translate(parse::parseQuery(text));
    (void)algebra::toSse(q);
  } catch (const ParseError&) {
  }
  try {
    auto u = algebra::translate(parse::parseUpdate(text));
    (void)algebra::toSse(u);
  } catch (const ParseError&) {
  }
  return 0;
}
