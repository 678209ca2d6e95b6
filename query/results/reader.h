// SPDX-License-Identifier: MIT
// Readers for SPARQL query results documents: JSON (.srj), XML (.srx), CSV, TSV, and result
// sets written in RDF with the DAWG rs: vocabulary (.ttl files of the W3C suites).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "query/error.h"
#include "query/results/format.h"
#include "query/results/table.h"

namespace rkg::query::results {

/// Parses a whole document in `format`. Literals always get a datatype (xsd:string for plain
/// ones, rdf:langString when tagged), as storage::Term requires.
///
/// JSON: the SPARQL 1.1 format, plus the older "typed-literal" type. XML: the SPARQL results
/// namespace (elements without a namespace are accepted too); results@ordered is reported.
/// CSV: fields `_:x` read as blank nodes, empty fields as unbound, all others as simple
/// literals (CSV does not say which were IRIs or typed literals: compare CSV tables through
/// csvProjection() of compare.h). TSV: full term syntax including abbreviated numbers and
/// booleans. A CSV/TSV table whose only column is `_askResult` with one row true/false
/// reads as an ASK answer (the form the writers use).
QueryResult readResults(std::string_view text, Format format);
QueryResult readJsonResults(std::string_view text);
QueryResult readXmlResults(std::string_view text);
QueryResult readCsvResults(std::string_view text);
QueryResult readTsvResults(std::string_view text);

/// The subject, predicate and object of one RDF statement.
using Triple = std::array<Term, 3>;

/// The result set described by `triples` with the vocabulary
/// <http://www.w3.org/2001/sw/DataAccess/tests/result-set#>: an rs:ResultSet with
/// rs:resultVariable, rs:solution/rs:binding/(rs:variable, rs:value) and optional rs:index
/// (rows are then sorted by it and `ordered` is set), or rs:boolean. nullopt when the triples
/// contain no rs:ResultSet (e.g. the expected graph of a CONSTRUCT test); throws
/// ResultsParseError when the result set is malformed.
std::optional<QueryResult> resultSetFromTriples(const std::vector<Triple>& triples);

/// Reads an RDF file (Turtle, N-Triples, ...; by extension) holding an rs:ResultSet.
/// `baseIri` resolves relative IRIs; empty means the file's own file:// IRI.
std::optional<QueryResult> readRdfResultSetFile(const std::string& path,
                                                const std::string& baseIri = {});

/// Reads a results file, choosing the reader by extension: .srj/.json, .srx/.xml, .csv, .tsv,
/// and .ttl/.nt/.rdf... as an RDF result set. Throws ResultsParseError (also when the file
/// cannot be read or, for RDF, holds no result set).
QueryResult readResultsFile(const std::string& path, const std::string& baseIri = {});

/// The file:// IRI of a local path (made absolute), as the conformance runner uses for bases.
std::string fileIri(const std::string& path);

}  // namespace rkg::query::results
