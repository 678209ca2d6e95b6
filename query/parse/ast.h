// SPDX-License-Identifier: MIT
// The SPARQL 1.1 abstract syntax tree produced by the parser. Plain value types: the tree owns
// all of its strings, so it outlives the query text. Shared building blocks (Node, Path,
// BasicExpr, Box) are reused by the algebra in query/algebra/.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "storage/term.h"

namespace rkg::query {

/// A copyable owning pointer: gives recursive value types deep-copy semantics.
template <class T>
class Box {
 public:
  Box() = default;
  Box(T value) : p_(std::make_unique<T>(std::move(value))) {}  // NOLINT: implicit on purpose
  Box(const Box& o) : p_(o.p_ ? std::make_unique<T>(*o.p_) : nullptr) {}
  Box(Box&&) noexcept = default;
  Box& operator=(const Box& o) {
    if (this != &o) p_ = o.p_ ? std::make_unique<T>(*o.p_) : nullptr;
    return *this;
  }
  Box& operator=(Box&&) noexcept = default;
  ~Box() = default;

  T& operator*() { return *p_; }
  const T& operator*() const { return *p_; }
  T* operator->() { return p_.get(); }
  const T* operator->() const { return p_.get(); }
  T* get() { return p_.get(); }
  const T* get() const { return p_.get(); }
  explicit operator bool() const { return p_ != nullptr; }

 private:
  std::unique_ptr<T> p_;
};

/// A term or a variable: what may stand in a triple pattern position. The first three kinds
/// have the values of storage::TermKind so that a constant converts to a TermView for free.
/// For a variable, `value` is the name without '?'/'$'. Names the parser or the algebra make up
/// cannot clash with user names: blank nodes written `[]` get labels starting with '.', the
/// algebra's variables for blank nodes start with '?', its other fresh variables with '.'.
struct Node {
  enum class Kind : std::uint8_t { Iri = 0, Blank = 1, Literal = 2, Var = 3 };
  Kind kind = Kind::Iri;
  std::string value;
  std::string datatype;  // literals only; always set (xsd:string, rdf:langString, ...)
  std::string lang;      // language-tagged literals only

  static Node var(std::string name) { return Node{Kind::Var, std::move(name), {}, {}}; }
  static Node iri(std::string iri) { return Node{Kind::Iri, std::move(iri), {}, {}}; }
  static Node blank(std::string label) { return Node{Kind::Blank, std::move(label), {}, {}}; }
  static Node literal(std::string lexical, std::string datatype, std::string lang = {}) {
    return Node{Kind::Literal, std::move(lexical), std::move(datatype), std::move(lang)};
  }
  static Node fromTerm(const storage::Term& t) {
    return Node{static_cast<Kind>(t.kind), t.value, t.datatype, t.lang};
  }

  bool isVar() const { return kind == Kind::Var; }
  bool isIri() const { return kind == Kind::Iri; }
  bool isBlank() const { return kind == Kind::Blank; }
  bool isLiteral() const { return kind == Kind::Literal; }
  /// The constant as a term view (precondition: !isVar()).
  storage::TermView termView() const {
    return {static_cast<storage::TermKind>(kind), value, datatype, lang};
  }
  storage::Term term() const { return storage::Term::fromView(termView()); }

  bool operator==(const Node&) const = default;
};

/// A property path (SPARQL 1.1 §9). `Link` is a plain IRI; `NegatedSet` has as children the
/// excluded `Link`s and `Inverse(Link)`s.
struct Path {
  enum class Kind : std::uint8_t {
    Link,
    Inverse,
    Sequence,
    Alternative,
    ZeroOrMore,
    OneOrMore,
    ZeroOrOne,
    NegatedSet
  };
  Kind kind = Kind::Link;
  std::string iri;             // Link only
  std::vector<Path> children;  // Inverse/ZeroOrMore/OneOrMore/ZeroOrOne: one; Seq/Alt: >= 2

  static Path link(std::string iri) { return Path{Kind::Link, std::move(iri), {}}; }
  static Path unary(Kind k, Path p) {
    Path r{k, {}, {}};
    r.children.push_back(std::move(p));
    return r;
  }
  bool operator==(const Path&) const = default;
};

/// Expression node kinds. `Builtin` carries the upper-case built-in name (e.g. "STRLEN",
/// "SAMETERM", "ISIRI"; URI and ISURI are kept as written, the evaluator maps synonyms);
/// `Function` carries the function IRI (also XSD casts such as xsd:integer);
/// `Aggregate` one of COUNT SUM MIN MAX AVG SAMPLE GROUP_CONCAT.
enum class ExprKind : std::uint8_t {
  Constant,  // `node` is a term
  Variable,  // `node` is a variable
  Or,
  And,
  Equal,
  NotEqual,
  Less,
  Greater,
  LessEqual,
  GreaterEqual,
  In,     // args[0] IN (args[1..])
  NotIn,  // args[0] NOT IN (args[1..])
  Add,
  Subtract,
  Multiply,
  Divide,
  UnaryPlus,
  UnaryMinus,
  Not,
  Builtin,
  Function,
  Aggregate,
  Exists,
  NotExists
};

/// An expression; `Pattern` is the graph pattern type inside EXISTS (AST group or algebra op).
template <class Pattern>
struct BasicExpr {
  ExprKind kind = ExprKind::Constant;
  bool distinct = false;      // aggregates and custom functions called with DISTINCT
  bool star = false;          // COUNT(*)
  bool hasSeparator = false;  // GROUP_CONCAT with SEPARATOR
  Node node;                  // Constant / Variable
  std::string name;           // Builtin name, Function IRI, Aggregate name
  std::string separator;      // GROUP_CONCAT separator
  std::vector<BasicExpr> args;
  Box<Pattern> pattern;  // Exists / NotExists

  static BasicExpr constant(Node n) {
    BasicExpr e;
    e.kind = ExprKind::Constant;
    e.node = std::move(n);
    return e;
  }
  static BasicExpr variable(std::string name) {
    BasicExpr e;
    e.kind = ExprKind::Variable;
    e.node = Node::var(std::move(name));
    return e;
  }
  static BasicExpr op(ExprKind k, std::vector<BasicExpr> args) {
    BasicExpr e;
    e.kind = k;
    e.args = std::move(args);
    return e;
  }
  static BasicExpr binary(ExprKind k, BasicExpr a, BasicExpr b) {
    BasicExpr e;
    e.kind = k;
    e.args.reserve(2);
    e.args.push_back(std::move(a));
    e.args.push_back(std::move(b));
    return e;
  }
  static BasicExpr call(ExprKind k, std::string name, std::vector<BasicExpr> args) {
    BasicExpr e;
    e.kind = k;
    e.name = std::move(name);
    e.args = std::move(args);
    return e;
  }
};

namespace ast {

struct GroupGraphPattern;
struct Query;
using Expr = BasicExpr<GroupGraphPattern>;

/// A triple pattern; when the predicate is a property path other than a plain IRI, `path` is
/// set and `p` is unused.
struct TriplePattern {
  Node s;
  Node p;
  Node o;
  Box<Path> path;
};

/// Rows of a VALUES block; std::nullopt is UNDEF.
struct ValuesBlock {
  std::vector<std::string> vars;
  std::vector<std::vector<std::optional<storage::Term>>> rows;
};

struct Element;

/// `{ ... }`: the elements of GroupGraphPatternSub in order, or a single SubSelectElement.
struct GroupGraphPattern {
  std::vector<Element> elements;
};

struct TriplesBlock {
  std::vector<TriplePattern> triples;
};
struct OptionalElement {
  GroupGraphPattern group;
};
struct MinusElement {
  GroupGraphPattern group;
};
/// GroupOrUnionGraphPattern: one branch is a plain nested group.
struct UnionElement {
  std::vector<GroupGraphPattern> branches;
};
struct GraphElement {
  Node name;  // IRI or variable
  GroupGraphPattern group;
};
struct ServiceElement {
  bool silent = false;
  Node endpoint;  // IRI or variable
  GroupGraphPattern group;
  /// What is sent to the endpoint: the prologue in force (BASE, PREFIXes) and
  /// "SELECT * WHERE" with the group's text as written (query/eval/service.h).
  std::string text;
};
struct FilterElement {
  Expr expr;
};
struct BindElement {
  Expr expr;
  std::string var;
};
struct ValuesElement {
  ValuesBlock values;
};
struct SubSelectElement {
  Box<Query> query;
};

struct Element {
  std::variant<TriplesBlock, OptionalElement, MinusElement, UnionElement, GraphElement,
               ServiceElement, FilterElement, BindElement, ValuesElement, SubSelectElement>
      v;
};

enum class QueryForm : std::uint8_t { Select, Construct, Ask, Describe };

struct SelectItem {
  std::string var;
  std::optional<Expr> expr;  // (expr AS ?var)
};
struct GroupCondition {
  Expr expr;
  std::string var;  // (expr AS ?var); empty otherwise
};
struct OrderCondition {
  Expr expr;
  bool descending = false;
};

struct Query {
  QueryForm form = QueryForm::Select;
  std::string baseIri;  // the BASE in force at the end of the prologue (may be empty)
  // SELECT
  bool distinct = false;
  bool reduced = false;
  bool selectStar = false;
  std::vector<SelectItem> select;
  // CONSTRUCT (for CONSTRUCT WHERE the template is the WHERE's triples)
  bool constructWhere = false;
  std::vector<TriplePattern> constructTemplate;
  // DESCRIBE
  bool describeStar = false;
  std::vector<Node> describe;
  // Dataset clauses
  std::vector<std::string> from;
  std::vector<std::string> fromNamed;
  bool hasWhere = true;  // DESCRIBE may omit WHERE
  GroupGraphPattern where;
  std::vector<GroupCondition> groupBy;
  std::vector<Expr> having;
  std::vector<OrderCondition> orderBy;
  std::optional<std::uint64_t> limit;
  std::optional<std::uint64_t> offset;
  std::optional<ValuesBlock> values;  // trailing VALUES
};

// ---- Update ----

/// A triple in a quad template/data block; `graph` is unset for the default graph.
struct QuadPattern {
  Node s;
  Node p;
  Node o;
  std::optional<Node> graph;
};

/// GraphRefAll / GraphOrDefault targets.
struct GraphTarget {
  enum class Kind : std::uint8_t { Default, Named, All, Graph };
  Kind kind = Kind::Default;
  std::string iri;  // Graph only
};

struct Load {
  bool silent = false;
  std::string source;
  std::optional<std::string> into;
};
struct Clear {
  bool silent = false;
  GraphTarget target;
};
struct Drop {
  bool silent = false;
  GraphTarget target;
};
struct Create {
  bool silent = false;
  std::string graph;
};
/// ADD, MOVE and COPY; `from`/`to` are Default or Graph.
struct Transfer {
  enum class Kind : std::uint8_t { Add, Move, Copy };
  Kind kind = Kind::Add;
  bool silent = false;
  GraphTarget from;
  GraphTarget to;
};
struct InsertData {
  std::vector<QuadPattern> quads;
};
struct DeleteData {
  std::vector<QuadPattern> quads;
};
struct DeleteWhere {
  std::vector<QuadPattern> quads;
};
struct UsingClause {
  std::string iri;
  bool named = false;
};
/// DELETE/INSERT ... WHERE (with WITH and USING).
struct Modify {
  std::optional<std::string> with;
  bool hasDelete = false;
  bool hasInsert = false;
  std::vector<QuadPattern> deleteTemplate;
  std::vector<QuadPattern> insertTemplate;
  std::vector<UsingClause> usingClauses;
  GroupGraphPattern where;
};

struct UpdateOperation {
  std::variant<Load, Clear, Drop, Create, Transfer, InsertData, DeleteData, DeleteWhere, Modify> v;
};

struct Update {
  std::vector<UpdateOperation> operations;
};

}  // namespace ast
}  // namespace rkg::query
