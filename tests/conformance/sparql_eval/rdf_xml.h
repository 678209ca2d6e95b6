// SPDX-License-Identifier: MIT
// A small RDF/XML reader (node and property elements, rdf:about/ID/nodeID/resource,
// rdf:datatype, xml:lang, xml:base, property attributes, rdf:parseType="Resource") for the
// few W3C SPARQL test data files written in RDF/XML.
#pragma once

#include <functional>
#include <string>

#include "storage/term.h"

namespace rkg::conformance {

using TripleSink =
    std::function<void(const storage::Term& s, const storage::Term& p, const storage::Term& o)>;

/// Parses the RDF/XML file at `path` with `baseIri`; throws std::runtime_error on bad XML.
void parseRdfXmlFile(const std::string& path, const std::string& baseIri, const TripleSink& sink);

}  // namespace rkg::conformance
