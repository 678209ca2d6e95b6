// SPDX-License-Identifier: MIT
// 64-bit term ids: dictionary sequence numbers, or small values inlined in the id itself.
#pragma once

#include <cstdint>
#include <optional>

#include "storage/term.h"

namespace rkg::storage {

/// A term id. The low 3 bits are an `IdTag`; the rest is a dictionary sequence number or an
/// inlined value. Ids are stored as the same 64 bits in SQLite's signed integers, and inlined
/// integers and dateTimes keep their numeric order under signed comparison, so a range filter
/// on them is an index range scan.
using TermId = std::uint64_t;

enum class IdTag : std::uint8_t {
  Iri = 0,
  Blank = 1,
  StringLiteral = 2,  ///< xsd:string and rdf:langString, in the dictionary
  TypedLiteral = 3,   ///< any other literal kept in the dictionary (incl. non-canonical numbers)
  Integer = 4,        ///< inline xsd:integer in canonical form, |v| < 2^59
  DateTime = 5,       ///< inline xsd:dateTime in UTC ("Z") with 0-3 fraction digits
  Boolean = 6,        ///< inline xsd:boolean "true"/"false"
};

/// The default graph's id. No dictionary term has it (sequence numbers start at 1).
inline constexpr TermId kDefaultGraph = 0;

inline IdTag idTag(TermId id) { return static_cast<IdTag>(id & 7u); }
inline bool isInlineId(TermId id) { return (id & 7u) >= 4u; }
inline std::int64_t toSql(TermId id) { return static_cast<std::int64_t>(id); }
inline TermId fromSql(std::int64_t v) { return static_cast<TermId>(v); }

/// The inline id of `t` when its value can be inlined and its lexical form is canonical
/// (so that decoding gives back exactly the written term).
std::optional<TermId> inlineId(const TermView& t);
/// The term an inline id stands for. Precondition: isInlineId(id).
Term inlineTerm(TermId id);

/// The dictionary tag a term gets when it is not inlined.
IdTag dictionaryTag(const TermView& t);

/// Inline-id value accessors, for evaluation without decoding.
std::int64_t inlineInteger(TermId id);
/// Milliseconds since 1970-01-01T00:00:00Z of an inline dateTime.
std::int64_t inlineDateTimeMillis(TermId id);

/// The inclusive id range of inline integers in [lo, hi].
std::pair<TermId, TermId> integerIdRange(std::int64_t lo, std::int64_t hi);
/// The inclusive id range of inline dateTimes in [loMillis, hiMillis].
std::pair<TermId, TermId> dateTimeIdRange(std::int64_t loMillis, std::int64_t hiMillis);

}  // namespace rkg::storage
