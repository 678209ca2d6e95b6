// SPDX-License-Identifier: MIT
// The SPARQL 1.1 algebra (§18.2) as plain value types, the translation from the AST, and a
// canonical S-expression (SSE) form for tests and EXPLAIN.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "query/parse/ast.h"

namespace rkg::query::algebra {

struct Op;
/// Expressions of the algebra: EXISTS patterns are algebra operators. In a translated query
/// aggregates appear only inside Group; elsewhere they are replaced by their result variable.
using Expr = BasicExpr<Op>;

/// A triple pattern. Blank nodes of query patterns have become variables named "?label"
/// (printed "??label"); they are never projected by SELECT *.
struct Triple {
  Node s;
  Node p;
  Node o;
  bool operator==(const Triple&) const = default;
};

/// Basic graph pattern; the empty BGP is the join identity (one empty solution).
struct Bgp {
  std::vector<Triple> triples;
};
/// A property path pattern that is not reducible to triples (§18.2.2.4).
struct PathPattern {
  Node s;
  Path path;
  Node o;
};
struct Join {
  Box<Op> left;
  Box<Op> right;
};
/// LeftJoin(left, right, filter): `filter` is a conjunction; empty means true.
struct LeftJoin {
  Box<Op> left;
  Box<Op> right;
  std::vector<Expr> filter;
};
/// Filter(conjunction of `exprs`, input).
struct Filter {
  std::vector<Expr> exprs;
  Box<Op> input;
};
struct Union {
  Box<Op> left;
  Box<Op> right;
};
struct Minus {
  Box<Op> left;
  Box<Op> right;
};
struct Graph {
  Node name;  // IRI or variable
  Box<Op> input;
};
struct Service {
  Node endpoint;  // IRI or variable
  bool silent = false;
  Box<Op> input;
  std::string text;  // the query sent to the endpoint (ast::ServiceElement::text)
};
/// Extend(input, var, expr) (BIND and SELECT expressions).
struct Extend {
  Box<Op> input;
  std::string var;
  Expr expr;
};
/// A grouping key; `var` is set for GROUP BY (expr AS ?var).
struct GroupKey {
  Expr expr;
  std::string var;
};
/// One aggregate computed per group, bound to `var` (fresh names ".0", ".1", ...).
struct AggregateBinding {
  std::string var;
  Expr aggregate;  // kind == ExprKind::Aggregate
};
/// Group + Aggregation + AggregateJoin of §18.2.4.1 in one operator: with no keys all
/// solutions form one group (which exists even when the input is empty).
struct Group {
  std::vector<GroupKey> keys;
  std::vector<AggregateBinding> aggregates;
  Box<Op> input;
};
/// Inline data (VALUES) as a multiset; std::nullopt is UNDEF.
struct Values {
  std::vector<std::string> vars;
  std::vector<std::vector<std::optional<storage::Term>>> rows;
};
struct OrderKey {
  Expr expr;
  bool descending = false;
};
struct OrderBy {
  Box<Op> input;
  std::vector<OrderKey> keys;
};
struct Project {
  Box<Op> input;
  std::vector<std::string> vars;
};
struct Distinct {
  Box<Op> input;
};
struct Reduced {
  Box<Op> input;
};
struct Slice {
  Box<Op> input;
  std::optional<std::uint64_t> offset;
  std::optional<std::uint64_t> limit;
};

struct Op {
  std::variant<Bgp, PathPattern, Join, LeftJoin, Filter, Union, Minus, Graph, Service, Extend,
               Group, Values, OrderBy, Project, Distinct, Reduced, Slice>
      v;

  template <class T>
  bool is() const {
    return std::holds_alternative<T>(v);
  }
  template <class T>
  const T& as() const {
    return std::get<T>(v);
  }
  template <class T>
  T& as() {
    return std::get<T>(v);
  }
};

// ---- simplifying constructors (§18.2.2.5 and obvious identities) ----

/// The empty BGP.
Op emptyBgp();
bool isEmptyBgp(const Op& op);
/// Join; an empty BGP on either side folds away, two BGPs merge into one.
Op join(Op left, Op right);
Op leftJoin(Op left, Op right, std::vector<Expr> filter);
/// Filter; no expressions returns `input`, a filter of a filter merges the conjunctions.
Op filter(std::vector<Expr> exprs, Op input);
Op unionOf(Op left, Op right);
Op minus(Op left, Op right);
Op extend(Op input, std::string var, Expr expr);

// ---- queries and updates ----

struct Query {
  ast::QueryForm form = ast::QueryForm::Select;
  Op op;
  /// CONSTRUCT template (blank nodes stay blank nodes: fresh per solution).
  std::vector<Triple> constructTemplate;
  /// DESCRIBE targets (variables and IRIs); for DESCRIBE * the in-scope variables.
  std::vector<Node> describe;
  std::vector<std::string> from;
  std::vector<std::string> fromNamed;
  std::string baseIri;
};

/// DELETE/INSERT ... WHERE; DELETE WHERE { QP } is translated to DELETE { QP } WHERE { QP }.
struct Modify {
  std::optional<std::string> with;
  std::vector<ast::QuadPattern> deleteTemplate;
  std::vector<ast::QuadPattern> insertTemplate;
  std::vector<ast::UsingClause> usingClauses;
  Op where;
};

struct UpdateOperation {
  std::variant<ast::Load, ast::Clear, ast::Drop, ast::Create, ast::Transfer, ast::InsertData,
               ast::DeleteData, Modify>
      v;
};

struct Update {
  std::vector<UpdateOperation> operations;
};

/// Translates a parsed query to the algebra (§18.2).
Query translate(const ast::Query& query);
/// Translates a group graph pattern alone (as in a WHERE clause).
Op translate(const ast::GroupGraphPattern& pattern);
Update translate(const ast::Update& update);

/// The variables an operator may bind, in first-appearance order (including internal ones,
/// whose names start with '?' or '.').
std::vector<std::string> inScopeVariables(const Op& op);

// ---- printing ----

/// Canonical multi-line SSE, e.g. "(project (?s)\n  (bgp\n    (triple ?s ?p ?o)))".
std::string toSse(const Op& op);
std::string toSse(const Query& query);
std::string toSse(const Update& update);
/// Single-line SSE of an expression.
std::string toSse(const Expr& expr);
/// SSE of a term or variable: <iri>, ?var, "lit"@en, "lit"^^<dt>, bare numbers/booleans when
/// their lexical form is the Turtle short form.
std::string toSse(const Node& node);

}  // namespace rkg::query::algebra
