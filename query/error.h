// SPDX-License-Identifier: MIT
// The errors of the query layer (parse, optimize, plan, evaluate, update, results documents):
// one hierarchy under QueryError, which the server maps to HTTP statuses.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace rkg::query {

/// Every error the query layer throws itself (storage errors pass through as they are).
class QueryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A syntax or static error in a query or update text, at the 1-based position of the
/// offending token.
class ParseError : public QueryError {
 public:
  ParseError(const std::string& message, unsigned line, unsigned column)
      : QueryError("line " + std::to_string(line) + ", column " + std::to_string(column) + ": " +
                   message),
        line(line),
        column(column),
        detail(message) {}
  unsigned line;
  unsigned column;
  std::string detail;  ///< the message without the position
};

/// A failure while evaluating a query (not an expression error, which is a value).
class EvaluationError : public QueryError {
 public:
  using QueryError::QueryError;
};

/// The request ran past its deadline (in parsing, optimizing, planning or evaluating). The
/// only timeout type of the code base.
class DeadlineExceeded : public QueryError {
 public:
  DeadlineExceeded() : QueryError("query deadline exceeded") {}
};

/// The query was cancelled by its caller.
class QueryCancelled : public QueryError {
 public:
  QueryCancelled() : QueryError("query cancelled") {}
};

/// A configured limit was hit (nesting depth, chain length, ...); the message names the limit
/// and its value, e.g. "expression nesting depth exceeds the limit max-expression-depth = 1000".
class LimitExceeded : public QueryError {
 public:
  LimitExceeded(std::string limit, std::uint64_t value, const std::string& what)
      : QueryError(what + " exceeds the limit " + limit + " = " + std::to_string(value)),
        limit(std::move(limit)),
        value(value) {}
  std::string limit;    ///< the limit's name
  std::uint64_t value;  ///< its configured value
};

/// An update that cannot be done as asked: a graph that is missing or already exists
/// (Failed), LOAD of a source outside the allowed folder (Forbidden).
class UpdateError : public QueryError {
 public:
  enum class Kind { Failed, Forbidden };
  UpdateError(Kind kind, const std::string& message) : QueryError(message), kind(kind) {}
  Kind kind;
};

/// A request the engine does not implement as configured (e.g. an update's WHERE clause
/// without a pattern evaluator).
class NotImplemented : public QueryError {
 public:
  using QueryError::QueryError;
};

/// A malformed SPARQL results document. `line` and `column` are 1-based, 0 when unknown.
class ResultsParseError : public QueryError {
 public:
  ResultsParseError(const std::string& message, unsigned line = 0, unsigned column = 0)
      : QueryError(line ? message + " (line " + std::to_string(line) + ", column " +
                              std::to_string(column) + ")"
                        : message),
        line(line),
        column(column) {}
  unsigned line;
  unsigned column;
};

}  // namespace rkg::query
