# SPDX-License-Identifier: MIT
# rkg_query_expr: SPARQL 1.1 operators and functions with XPath/XSD semantics (values, casts,
# built-ins, ORDER BY order, aggregate helpers). Called on already evaluated argument terms.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(ICU REQUIRED COMPONENTS uc)
pkg_check_modules(PCRE2 REQUIRED IMPORTED_TARGET libpcre2-8)
pkg_check_modules(GMP REQUIRED IMPORTED_TARGET gmp)

add_library(rkg_query_expr
  decimal.cpp
  datetime.cpp
  value.cpp
  operators.cpp
  unicode.cpp
  regex.cpp
  iri.cpp
  functions.cpp
  extension.cpp
  order.cpp
  aggregate.cpp
)
target_link_libraries(rkg_query_expr
  PUBLIC rkg_storage
  PRIVATE PkgConfig::GMP PkgConfig::PCRE2 OpenSSL::Crypto ICU::uc)
