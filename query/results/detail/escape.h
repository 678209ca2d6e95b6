// SPDX-License-Identifier: MIT
// Escaping for the results formats (internal to the writers; the tests include it too).
#pragma once

#include <string>
#include <string_view>

#include "storage/term.h"

namespace rkg::query::results::escape {

/// Appends `s` as the body of a JSON string (no quotes). Control characters become \b \f \n
/// \r \t or \u00XX, " and \ are escaped, U+2028/U+2029 become \u2028/\u2029, and every byte
/// that does not start a well-formed UTF-8 sequence (including encoded surrogates and
/// overlong forms) becomes U+FFFD.
void appendJsonString(std::string& out, std::string_view s);

/// Appends `s` as XML character data: & < > escaped, CR as &#13;.
void appendXmlText(std::string& out, std::string_view s);
/// Appends `s` as a double-quoted XML attribute value body: also " and tab/LF/CR as
/// character references (which attribute-value normalisation would otherwise turn into
/// spaces). In both, characters XML 1.0 cannot carry and ill-formed UTF-8 become U+FFFD.
void appendXmlAttribute(std::string& out, std::string_view s);

/// Appends `s` as one CSV field: quoted (with doubled quotes) when it holds , " CR or LF.
void appendCsvField(std::string& out, std::string_view s);

/// Whether the literal's lexical form may be written bare in Turtle/TSV for its datatype
/// (xsd:integer, xsd:decimal or xsd:double with Turtle's INTEGER/DECIMAL/DOUBLE syntax).
bool isAbbreviableNumber(storage::TermView literal);

/// The datatype (xsd:integer, xsd:decimal or xsd:double) whose Turtle number syntax
/// `lexical` has, or an empty view when it has none.
std::string_view turtleNumberDatatype(std::string_view lexical);

/// Appends the TSV form of `t` (N-Triples syntax, numbers abbreviated when allowed).
void appendTsvTerm(std::string& out, storage::TermView t);

/// Length of the well-formed UTF-8 sequence starting at s[i], or 0 when ill-formed.
std::size_t utf8SequenceLength(std::string_view s, std::size_t i);

}  // namespace rkg::query::results::escape
