# SPDX-License-Identifier: MIT
# rkg_query_results: SPARQL query results formats (JSON, XML, CSV, TSV): streaming writers,
# readers, content negotiation, and the result comparison the W3C conformance runner uses.
find_package(EXPAT REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(rkg_query_results
  format.cpp
  detail/escape.cpp
  table.cpp
  writer.cpp
  reader.cpp
  json_reader.cpp
  xml_reader.cpp
  text_readers.cpp
  rdf_reader.cpp
  compare.cpp
)
target_link_libraries(rkg_query_results
  PUBLIC rkg_storage
  PRIVATE EXPAT::EXPAT nlohmann_json::nlohmann_json)
