// SPDX-License-Identifier: MIT
// Recursive-descent parser for SPARQL 1.1 Query and Update (grammar §19.8). Each member
// function is named after the grammar production it parses; the number is the rule's.
#include "query/parse/parser.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <unordered_map>
#include <unordered_set>

#include "query/expr/extension.h"
#include "query/expr/functions.h"
#include "query/parse/detail/lexer.h"
#include "storage/iri.h"

namespace rkg::query::parse {

using namespace rkg::query::ast;
namespace vocab = rkg::storage::vocab;

namespace {

bool ieq(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'a' && x <= 'z') x = static_cast<char>(x - 32);
    if (y >= 'a' && y <= 'z') y = static_cast<char>(y - 32);
    if (x != y) return false;
  }
  return true;
}

std::string upper(std::string_view s) {
  std::string r(s);
  for (char& c : r)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 32);
  return r;
}

constexpr std::string_view kRdfFirst = "http://www.w3.org/1999/02/22-rdf-syntax-ns#first";
constexpr std::string_view kRdfRest = "http://www.w3.org/1999/02/22-rdf-syntax-ns#rest";
constexpr std::string_view kRdfNil = "http://www.w3.org/1999/02/22-rdf-syntax-ns#nil";

// Built-in calls of rule [121] BuiltInCall come from the one table of built-ins,
// expr::builtins() (EXISTS and NOT EXISTS are parsed by their own rules).
// The argument syntax of a built-in follows from its arity: '(' Var ')' for BOUND, NIL for
// none, an ExpressionList when variadic, NIL or '(' Expression ')' for an optional one (BNODE),
// else '(' Expression (',' Expression)* ')'.
enum class ArgShape : std::uint8_t { Fixed, NilOnly, ExprList, BoundVar, Optional };
ArgShape argShape(const expr::BuiltinSpec& b) {
  if (b.id == expr::Builtin::Bound) return ArgShape::BoundVar;
  if (b.arity.max == 0) return ArgShape::NilOnly;
  if (b.arity.max == expr::kVariadic) return ArgShape::ExprList;
  if (b.arity.min == 0) return ArgShape::Optional;
  return ArgShape::Fixed;
}

bool isAggregateName(std::string_view w) {
  return ieq(w, "COUNT") || ieq(w, "SUM") || ieq(w, "MIN") || ieq(w, "MAX") || ieq(w, "AVG") ||
         ieq(w, "SAMPLE") || ieq(w, "GROUP_CONCAT");
}

// ---- variable scope (§18.2.1) ----

using VarSet = std::unordered_set<std::string>;

void addNodeVar(VarSet& out, const Node& n) {
  if (n.isVar()) out.insert(n.value);
}

void inScope(const GroupGraphPattern& g, VarSet& out);

void projectedVars(const Query& q, VarSet& out) {
  if (q.selectStar) {
    inScope(q.where, out);
    if (q.values)
      for (const auto& v : q.values->vars) out.insert(v);
  } else {
    for (const auto& s : q.select) out.insert(s.var);
  }
}

void inScope(const Element& e, VarSet& out) {
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, TriplesBlock>) {
          for (const auto& t : x.triples) {
            addNodeVar(out, t.s);
            if (!t.path) addNodeVar(out, t.p);
            addNodeVar(out, t.o);
          }
        } else if constexpr (std::is_same_v<T, OptionalElement>) {
          inScope(x.group, out);
        } else if constexpr (std::is_same_v<T, UnionElement>) {
          for (const auto& b : x.branches) inScope(b, out);
        } else if constexpr (std::is_same_v<T, GraphElement>) {
          addNodeVar(out, x.name);
          inScope(x.group, out);
        } else if constexpr (std::is_same_v<T, ServiceElement>) {
          addNodeVar(out, x.endpoint);
          inScope(x.group, out);
        } else if constexpr (std::is_same_v<T, BindElement>) {
          out.insert(x.var);
        } else if constexpr (std::is_same_v<T, ValuesElement>) {
          for (const auto& v : x.values.vars) out.insert(v);
        } else if constexpr (std::is_same_v<T, SubSelectElement>) {
          projectedVars(*x.query, out);
        }
        // MINUS and FILTER bind nothing.
      },
      e.v);
}

void inScope(const GroupGraphPattern& g, VarSet& out) {
  for (const auto& e : g.elements) inScope(e, out);
}

bool containsAggregate(const Expr& e) {
  if (e.kind == ExprKind::Aggregate) return true;
  for (const auto& a : e.args)
    if (containsAggregate(a)) return true;
  return false;
}

// Variables used in `e` outside aggregates (EXISTS patterns are not looked into).
void varsOutsideAggregates(const Expr& e, std::vector<const std::string*>& out) {
  if (e.kind == ExprKind::Aggregate) return;
  if (e.kind == ExprKind::Variable) out.push_back(&e.node.value);
  for (const auto& a : e.args) varsOutsideAggregates(a, out);
}

class Parser {
 public:
  Parser(std::string_view text, const Options& options)
      : lex_(text),
        base_(options.baseIri),
        baseIsAbsolute_(storage::hasIriScheme(base_)),
        maxDepth_(options.maxDepth),
        deadline_(options.deadline) {
    for (const auto& [p, ns] : options.prefixes) prefixes_[p] = ns;
    next();
  }

  Query parseQueryUnit() {
    // [1] QueryUnit ::= Query
    Query q = query();
    expect(TokenKind::Eof, "end of query");
    return q;
  }

  Update parseUpdateUnit() {
    // [3] UpdateUnit ::= Update
    Update u = update();
    expect(TokenKind::Eof, "';' or end of update");
    return u;
  }

 private:
  // Bounds the depth of the AST, and so the recursion of every stage after the parser, so
  // that hostile input cannot overflow a stack: a nested group, expression, path or triples
  // node is one level (DepthGuard), and so is each link of a chain the AST or the algebra
  // nests (ChainGuard): a binary operator, a UNION branch, a group element other than a
  // FILTER or a triples block, a SELECT expression.
  struct DepthGuard {
    Parser& p;
    explicit DepthGuard(Parser& p) : p(p) {
      if (++p.depth_ > p.maxDepth_) p.tooDeep();
    }
    ~DepthGuard() { --p.depth_; }
  };
  struct ChainGuard {
    Parser& p;
    unsigned links = 0;
    explicit ChainGuard(Parser& p) : p(p) {}
    void link() {
      ++links;
      if (++p.depth_ > p.maxDepth_) p.tooDeep();
    }
    ~ChainGuard() { p.depth_ -= links; }
  };
  [[noreturn]] void tooDeep() const {
    throw LimitExceeded("max-query-depth", maxDepth_,
                        "line " + std::to_string(tok_.line) + ", column " +
                            std::to_string(columnOf(lex_.source(), tok_.lineStart, tok_.offset)) +
                            ": the query's nesting depth");
  }

  // Where a token was; the column is computed only when an error is reported.
  struct Pos {
    unsigned line;
    std::size_t lineStart, offset;
  };
  Pos pos(const Token& t) const { return {t.line, t.lineStart, t.offset}; }

  // ---------------------------------------------------------------- tokens

  void next() {
    lex_.next(tok_);
    if (deadline_ && (++tokens_ & 1023) == 0 && std::chrono::steady_clock::now() > *deadline_)
      throw DeadlineExceeded();
  }

  /// The BASE and PREFIX declarations in force, for the text a SERVICE sends.
  std::string servicePrologue() const {
    std::string out;
    if (!base_.empty()) out += "BASE <" + base_ + ">\n";
    for (const auto& [p, ns] : prefixes_) out += "PREFIX " + p + ": <" + ns + ">\n";
    return out;
  }

  [[noreturn]] void errorAt(const Token& t, const std::string& msg) const {
    throw ParseError(msg, t.line, columnOf(lex_.source(), t.lineStart, t.offset));
  }
  [[noreturn]] void errorAt(const Pos& p, const std::string& msg) const {
    throw ParseError(msg, p.line, columnOf(lex_.source(), p.lineStart, p.offset));
  }

  std::string found() const {
    if (tok_.kind == TokenKind::Eof) return "end of input";
    std::string_view t = tok_.text;
    if (t.size() > 40) return "'" + std::string(t.substr(0, 40)) + "...'";
    return "'" + std::string(t) + "'";
  }

  [[noreturn]] void expected(std::string_view what) const {
    errorAt(tok_, "expected " + std::string(what) + ", found " + found());
  }

  bool is(TokenKind k) const { return tok_.kind == k; }
  bool isKw(std::string_view kw) const {
    return tok_.kind == TokenKind::Name && ieq(tok_.text, kw);
  }
  bool isA() const { return tok_.kind == TokenKind::Name && tok_.text == "a"; }

  bool accept(TokenKind k) {
    if (tok_.kind != k) return false;
    next();
    return true;
  }
  bool acceptKw(std::string_view kw) {
    if (!isKw(kw)) return false;
    next();
    return true;
  }
  void expect(TokenKind k, std::string_view what = {}) {
    if (tok_.kind != k) expected(what.empty() ? describe(k) : what);
    next();
  }
  void expectKw(std::string_view kw) {
    if (!isKw(kw)) expected("'" + std::string(kw) + "'");
    next();
  }

  // ---------------------------------------------------------------- IRIs, terms

  // Absolute IRIs are kept exactly as written; relative ones resolve against the base.
  std::string resolve(std::string&& iri) const {
    if (!baseIsAbsolute_ || storage::hasIriScheme(iri)) return std::move(iri);
    return storage::resolveIri(base_, iri);
  }

  // [136] iri ::= IRIREF | PrefixedName
  std::string iri() {
    std::string r;
    if (is(TokenKind::IriRef)) {
      r = resolve(std::move(tok_.value));
    } else if (is(TokenKind::PNameLn) || is(TokenKind::PNameNs)) {
      r = prefixedName();
    } else {
      expected("an IRI");
    }
    next();
    return r;
  }

  bool atIri() const {
    return is(TokenKind::IriRef) || is(TokenKind::PNameLn) || is(TokenKind::PNameNs);
  }

  // [137] PrefixedName ::= PNAME_LN | PNAME_NS   (does not consume)
  std::string prefixedName() const {
    auto it = prefixes_.find(tok_.value);
    if (it == prefixes_.end()) errorAt(tok_, "undefined prefix '" + tok_.value + ":'");
    std::string r;
    r.reserve(it->second.size() + tok_.local.size());
    r.append(it->second).append(tok_.local);
    return r;
  }

  // [4] Prologue ::= ( BaseDecl | PrefixDecl )*
  void prologue() {
    for (;;) {
      if (isKw("BASE")) {
        baseDecl();
      } else if (isKw("PREFIX")) {
        prefixDecl();
      } else {
        return;
      }
    }
  }

  // [5] BaseDecl ::= 'BASE' IRIREF
  void baseDecl() {
    next();
    if (!is(TokenKind::IriRef)) expected("an IRI after BASE");
    base_ = resolve(std::move(tok_.value));
    baseIsAbsolute_ = storage::hasIriScheme(base_);
    next();
  }

  // [6] PrefixDecl ::= 'PREFIX' PNAME_NS IRIREF
  void prefixDecl() {
    next();
    if (!is(TokenKind::PNameNs)) expected("a prefix such as 'ex:' after PREFIX");
    std::string prefix = std::move(tok_.value);
    next();
    if (!is(TokenKind::IriRef)) expected("an IRI in PREFIX declaration");
    prefixes_[std::move(prefix)] = resolve(std::move(tok_.value));
    next();
  }

  // [78] Var ::= VAR1 | VAR2
  std::string var() {
    if (!is(TokenKind::Var)) expected("a variable");
    std::string v = std::move(tok_.value);
    next();
    return v;
  }

  Node freshBlank() {
    std::string label(1, '.');
    label += std::to_string(anonCounter_++);
    return Node::blank(std::move(label));
  }

  Node blankLabel() {
    // [138] BlankNode ::= BLANK_NODE_LABEL | ANON
    if (noBlankNodes_) errorAt(tok_, "blank nodes are not allowed in " + noBlankWhere_);
    if (is(TokenKind::Anon)) {
      next();
      return freshBlank();
    }
    std::string label = tok_.value;
    if (labelScope_) {
      auto [it, inserted] = labelScope_->try_emplace(label, currentBlock_);
      if (!inserted && it->second != currentBlock_)
        errorAt(tok_, "blank node label '_:" + label +
                          "' is used in two different basic graph patterns or operations");
    }
    next();
    return Node::blank(std::move(label));
  }

  // [129] RDFLiteral ::= String ( LANGTAG | ( '^^' iri ) )?
  Node rdfLiteral() {
    std::string lexical = std::move(tok_.value);
    next();
    if (is(TokenKind::LangTag)) {
      std::string lang = std::move(tok_.value);
      next();
      return Node::literal(std::move(lexical), std::string(vocab::kRdfLangString), std::move(lang));
    }
    if (accept(TokenKind::CaretCaret)) return Node::literal(std::move(lexical), iri());
    return Node::literal(std::move(lexical), std::string(vocab::kXsdString));
  }

  // [130] NumericLiteral (the token keeps its sign and lexical form)
  Node numericLiteral() {
    std::string_view dt = is(TokenKind::Integer)   ? vocab::kXsdInteger
                          : is(TokenKind::Decimal) ? vocab::kXsdDecimal
                                                   : vocab::kXsdDouble;
    Node n = Node::literal(std::string(tok_.text), std::string(dt));
    next();
    return n;
  }

  bool atNumber() const {
    return is(TokenKind::Integer) || is(TokenKind::Decimal) || is(TokenKind::Double);
  }
  bool atBoolean() const { return isKw("true") || isKw("false"); }

  // [134] BooleanLiteral
  Node booleanLiteral() {
    Node n = Node::literal(isKw("true") ? "true" : "false", std::string(vocab::kXsdBoolean));
    next();
    return n;
  }

  bool atGraphTerm() const {
    return atIri() || is(TokenKind::String) || atNumber() || atBoolean() ||
           is(TokenKind::BlankLabel) || is(TokenKind::Anon) || is(TokenKind::Nil);
  }

  // [109] GraphTerm ::= iri | RDFLiteral | NumericLiteral | BooleanLiteral | BlankNode | NIL
  Node graphTerm() {
    if (atIri()) return Node::iri(iri());
    if (is(TokenKind::String)) return rdfLiteral();
    if (atNumber()) return numericLiteral();
    if (atBoolean()) return booleanLiteral();
    if (is(TokenKind::BlankLabel) || is(TokenKind::Anon)) return blankLabel();
    if (is(TokenKind::Nil)) {
      next();
      return Node::iri(std::string(kRdfNil));
    }
    expected("an RDF term");
  }

  // [106] VarOrTerm ::= Var | GraphTerm
  Node varOrTerm() {
    if (is(TokenKind::Var)) {
      if (noVariables_) errorAt(tok_, "variables are not allowed in " + noVarWhere_);
      return Node::var(var());
    }
    return graphTerm();
  }

  // [107] VarOrIri ::= Var | iri
  Node varOrIri() {
    if (is(TokenKind::Var)) {
      if (noVariables_) errorAt(tok_, "variables are not allowed in " + noVarWhere_);
      return Node::var(var());
    }
    if (atIri()) return Node::iri(iri());
    expected("a variable or an IRI");
  }

  // ---------------------------------------------------------------- queries

  // [2] Query ::= Prologue ( SelectQuery | ConstructQuery | DescribeQuery | AskQuery )
  //               ValuesClause
  Query query() {
    prologue();
    Query q;
    if (isKw("SELECT")) {
      selectQuery(q);
    } else if (isKw("CONSTRUCT")) {
      constructQuery(q);
    } else if (isKw("DESCRIBE")) {
      describeQuery(q);
    } else if (isKw("ASK")) {
      askQuery(q);
    } else {
      expected("SELECT, CONSTRUCT, DESCRIBE or ASK");
    }
    valuesClause(q);
    q.baseIri = base_;
    return q;
  }

  // [7] SelectQuery ::= SelectClause DatasetClause* WhereClause SolutionModifier
  void selectQuery(Query& q) {
    q.form = QueryForm::Select;
    std::vector<Pos> positions;
    selectClause(q, positions);
    while (isKw("FROM")) datasetClause(q);
    whereClause(q);
    solutionModifier(q);
    checkSelect(q, positions);
  }

  // [8] SubSelect ::= SelectClause WhereClause SolutionModifier ValuesClause
  Query subSelect() {
    Query q;
    q.form = QueryForm::Select;
    std::vector<Pos> positions;
    selectClause(q, positions);
    whereClause(q);
    solutionModifier(q);
    valuesClause(q);
    checkSelect(q, positions);
    return q;
  }

  // [9] SelectClause ::= 'SELECT' ( 'DISTINCT' | 'REDUCED' )? ( ( Var | ( '(' Expression 'AS'
  //     Var ')' ) )+ | '*' )
  // `positions` receives where each projected variable (or the '*') was written.
  void selectClause(Query& q, std::vector<Pos>& positions) {
    expectKw("SELECT");
    if (acceptKw("DISTINCT")) {
      q.distinct = true;
    } else if (acceptKw("REDUCED")) {
      q.reduced = true;
    }
    if (is(TokenKind::Star)) {
      positions.push_back(pos(tok_));
      next();
      q.selectStar = true;
      return;
    }
    ChainGuard chain(*this);
    for (;;) {
      if (is(TokenKind::Var)) {
        positions.push_back(pos(tok_));
        q.select.push_back(SelectItem{var(), std::nullopt});
      } else if (is(TokenKind::LParen)) {
        chain.link();
        next();
        Expr e = withAggregates([&] { return expression(); });
        if (!isKw("AS")) expected("AS in a SELECT expression");
        next();
        const Pos at = pos(tok_);
        positions.push_back(pos(tok_));
        std::string v = var();
        for (const auto& s : q.select)
          if (s.var == v) errorAt(at, "variable ?" + v + " is already used in the SELECT clause");
        expect(TokenKind::RParen);
        q.select.push_back(SelectItem{std::move(v), std::move(e)});
      } else {
        break;
      }
    }
    if (q.select.empty()) expected("a variable, '(' or '*' in SELECT");
  }

  // [10] ConstructQuery
  void constructQuery(Query& q) {
    q.form = QueryForm::Construct;
    expectKw("CONSTRUCT");
    if (is(TokenKind::LBrace)) {
      constructTemplate(q);
      while (isKw("FROM")) datasetClause(q);
      whereClause(q);
      solutionModifier(q);
      return;
    }
    // CONSTRUCT WHERE { TriplesTemplate? }
    while (isKw("FROM")) datasetClause(q);
    expectKw("WHERE");
    expect(TokenKind::LBrace);
    q.constructWhere = true;
    TriplesBlock block;
    currentBlock_ = ++blockCounter_;
    labelScope_ = &patternLabels_;
    triplesTemplate(block.triples);
    labelScope_ = nullptr;
    expect(TokenKind::RBrace, "'}' (CONSTRUCT WHERE allows only triple patterns)");
    q.constructTemplate = block.triples;
    q.where.elements.push_back(Element{std::move(block)});
    solutionModifier(q);
  }

  // [11] DescribeQuery ::= 'DESCRIBE' ( VarOrIri+ | '*' ) DatasetClause* WhereClause?
  //      SolutionModifier
  void describeQuery(Query& q) {
    q.form = QueryForm::Describe;
    expectKw("DESCRIBE");
    if (accept(TokenKind::Star)) {
      q.describeStar = true;
    } else {
      do {
        q.describe.push_back(varOrIri());
      } while (is(TokenKind::Var) || atIri());
    }
    while (isKw("FROM")) datasetClause(q);
    if (isKw("WHERE") || is(TokenKind::LBrace)) {
      whereClause(q);
    } else {
      q.hasWhere = false;
    }
    solutionModifier(q);
  }

  // [12] AskQuery ::= 'ASK' DatasetClause* WhereClause SolutionModifier
  void askQuery(Query& q) {
    q.form = QueryForm::Ask;
    expectKw("ASK");
    while (isKw("FROM")) datasetClause(q);
    whereClause(q);
    solutionModifier(q);
  }

  // [13] DatasetClause ::= 'FROM' ( DefaultGraphClause | NamedGraphClause )
  void datasetClause(Query& q) {
    expectKw("FROM");
    if (acceptKw("NAMED")) {
      q.fromNamed.push_back(iri());  // [15] NamedGraphClause
    } else {
      q.from.push_back(iri());  // [14] DefaultGraphClause
    }
  }

  // [17] WhereClause ::= 'WHERE'? GroupGraphPattern
  void whereClause(Query& q) {
    acceptKw("WHERE");
    if (!is(TokenKind::LBrace)) expected("'{' to start the WHERE clause");
    labelScope_ = &patternLabels_;
    q.where = groupGraphPattern();
  }

  template <class F>
  Expr withAggregates(F&& f) {
    bool save = aggregatesAllowed_;
    aggregatesAllowed_ = true;
    Expr e = f();
    aggregatesAllowed_ = save;
    return e;
  }

  // [18] SolutionModifier ::= GroupClause? HavingClause? OrderClause? LimitOffsetClauses?
  void solutionModifier(Query& q) {
    if (isKw("GROUP")) groupClause(q);
    if (isKw("HAVING")) havingClause(q);
    if (isKw("ORDER")) orderClause(q);
    if (isKw("LIMIT") || isKw("OFFSET")) limitOffsetClauses(q);
  }

  bool atConstraintStart() const {
    return is(TokenKind::LParen) || atIri() ||
           (is(TokenKind::Name) && (expr::findBuiltin(tok_.text) || isAggregateName(tok_.text) ||
                                    isKw("EXISTS") || isKw("NOT")));
  }

  // [19] GroupClause ::= 'GROUP' 'BY' GroupCondition+
  void groupClause(Query& q) {
    expectKw("GROUP");
    expectKw("BY");
    do {
      q.groupBy.push_back(groupCondition());
    } while (is(TokenKind::Var) || atConstraintStart());
  }

  // [20] GroupCondition ::= BuiltInCall | FunctionCall | '(' Expression ( 'AS' Var )? ')' | Var
  GroupCondition groupCondition() {
    GroupCondition c;
    if (is(TokenKind::Var)) {
      c.expr = Expr::variable(var());
    } else if (accept(TokenKind::LParen)) {
      c.expr = expression();
      if (acceptKw("AS")) c.var = var();
      expect(TokenKind::RParen);
    } else if (atIri()) {
      c.expr = functionCall();
    } else if (is(TokenKind::Name) && atConstraintStart()) {
      c.expr = builtInCall();
    } else {
      expected("a GROUP BY condition");
    }
    return c;
  }

  // [21] HavingClause ::= 'HAVING' HavingCondition+
  void havingClause(Query& q) {
    expectKw("HAVING");
    do {
      q.having.push_back(withAggregates([&] { return constraint(); }));  // [22]
    } while (atConstraintStart());
  }

  // [23] OrderClause ::= 'ORDER' 'BY' OrderCondition+
  void orderClause(Query& q) {
    expectKw("ORDER");
    expectKw("BY");
    do {
      q.orderBy.push_back(orderCondition());
    } while (is(TokenKind::Var) || isKw("ASC") || isKw("DESC") || atConstraintStart());
  }

  // [24] OrderCondition ::= ( ( 'ASC' | 'DESC' ) BrackettedExpression ) | ( Constraint | Var )
  OrderCondition orderCondition() {
    OrderCondition c;
    if (isKw("ASC") || isKw("DESC")) {
      c.descending = isKw("DESC");
      next();
      if (!is(TokenKind::LParen)) expected("'(' after ASC/DESC");
      c.expr = withAggregates([&] { return brackettedExpression(); });
    } else if (is(TokenKind::Var)) {
      c.expr = Expr::variable(var());
    } else {
      c.expr = withAggregates([&] { return constraint(); });
    }
    return c;
  }

  std::uint64_t integerValue() {
    if (!is(TokenKind::Integer) || tok_.signedNumber) expected("a non-negative integer");
    std::uint64_t v = 0;
    for (char c : tok_.text) {
      std::uint64_t d = static_cast<std::uint64_t>(c - '0');
      if (v > (std::numeric_limits<std::uint64_t>::max() - d) / 10) {
        v = std::numeric_limits<std::uint64_t>::max();
        break;
      }
      v = v * 10 + d;
    }
    next();
    return v;
  }

  // [25] LimitOffsetClauses ::= LimitClause OffsetClause? | OffsetClause LimitClause?
  void limitOffsetClauses(Query& q) {
    if (acceptKw("LIMIT")) {
      q.limit = integerValue();  // [26]
      if (acceptKw("OFFSET")) q.offset = integerValue();
    } else {
      expectKw("OFFSET");
      q.offset = integerValue();  // [27]
      if (acceptKw("LIMIT")) q.limit = integerValue();
    }
  }

  // [28] ValuesClause ::= ( 'VALUES' DataBlock )?
  void valuesClause(Query& q) {
    if (acceptKw("VALUES")) q.values = dataBlock();
  }

  // [62] DataBlock ::= InlineDataOneVar | InlineDataFull
  ValuesBlock dataBlock() {
    ValuesBlock b;
    if (is(TokenKind::Var)) {
      // [63] InlineDataOneVar ::= Var '{' DataBlockValue* '}'
      b.vars.push_back(var());
      expect(TokenKind::LBrace);
      while (!is(TokenKind::RBrace)) {
        b.rows.emplace_back();
        b.rows.back().push_back(dataBlockValue());
      }
      next();
      return b;
    }
    // [64] InlineDataFull ::= ( NIL | '(' Var* ')' ) '{' ( '(' DataBlockValue* ')' | NIL )* '}'
    if (!accept(TokenKind::Nil)) {
      expect(TokenKind::LParen, "a variable or '(' after VALUES");
      while (is(TokenKind::Var)) {
        std::string v = var();
        if (std::find(b.vars.begin(), b.vars.end(), v) != b.vars.end())
          expected("distinct variables in VALUES");
        b.vars.push_back(std::move(v));
      }
      expect(TokenKind::RParen, "a variable or ')'");
    }
    expect(TokenKind::LBrace);
    for (;;) {
      if (is(TokenKind::Nil)) {
        if (!b.vars.empty())
          errorAt(tok_,
                  "VALUES row has 0 values but " + std::to_string(b.vars.size()) + " variables");
        next();
        b.rows.emplace_back();
        continue;
      }
      if (!is(TokenKind::LParen)) break;
      const Pos at = pos(tok_);
      next();
      std::vector<std::optional<storage::Term>> row;
      row.reserve(b.vars.size());
      while (!is(TokenKind::RParen)) row.push_back(dataBlockValue());
      next();
      if (row.size() != b.vars.size())
        errorAt(at, "VALUES row has " + std::to_string(row.size()) + " values but " +
                        std::to_string(b.vars.size()) + " variables");
      b.rows.push_back(std::move(row));
    }
    expect(TokenKind::RBrace, "'(' or '}' in VALUES");
    return b;
  }

  // [65] DataBlockValue ::= iri | RDFLiteral | NumericLiteral | BooleanLiteral | 'UNDEF'
  std::optional<storage::Term> dataBlockValue() {
    if (acceptKw("UNDEF")) return std::nullopt;
    Node n;
    if (atIri()) {
      n = Node::iri(iri());
    } else if (is(TokenKind::String)) {
      n = rdfLiteral();
    } else if (atNumber()) {
      n = numericLiteral();
    } else if (atBoolean()) {
      n = booleanLiteral();
    } else {
      expected("an IRI, a literal or UNDEF");
    }
    return storage::Term{static_cast<storage::TermKind>(n.kind), std::move(n.value),
                         std::move(n.datatype), std::move(n.lang)};
  }

  // ---------------------------------------------------------------- static checks

  // §18.2.4.1 and §18.2.1: the scoping rules of SELECT.
  void checkSelect(const Query& q, const std::vector<Pos>& positions) {
    auto fail = [&](std::size_t item, const std::string& msg) {
      if (item < positions.size()) errorAt(positions[item], msg);
      throwStatic(msg);
    };
    VarSet whereVars;
    bool needWhere = false;
    for (const auto& s : q.select) needWhere = needWhere || s.expr.has_value();
    if (needWhere) inScope(q.where, whereVars);
    // (expr AS ?v): ?v must not be in scope in the pattern nor earlier in the clause.
    for (std::size_t i = 0; i < q.select.size(); ++i) {
      const auto& s = q.select[i];
      if (!s.expr) continue;
      if (whereVars.count(s.var))
        fail(i, "variable ?" + s.var + " is assigned in SELECT but already bound in WHERE");
      for (std::size_t j = 0; j < i; ++j)
        if (q.select[j].var == s.var)
          fail(i, "variable ?" + s.var + " is already used in the SELECT clause");
    }
    bool grouped = !q.groupBy.empty();
    for (const auto& s : q.select)
      if (s.expr && containsAggregate(*s.expr)) grouped = true;
    for (const auto& h : q.having)
      if (containsAggregate(h)) grouped = true;
    for (const auto& o : q.orderBy)
      if (containsAggregate(o.expr)) grouped = true;
    if (!grouped) return;
    if (q.selectStar) fail(0, "SELECT * is not allowed with GROUP BY or aggregates");
    VarSet keys;
    for (const auto& g : q.groupBy) {
      if (!g.var.empty()) {
        keys.insert(g.var);
      } else if (g.expr.kind == ExprKind::Variable) {
        keys.insert(g.expr.node.value);
      }
    }
    std::vector<const std::string*> used;
    for (std::size_t i = 0; i < q.select.size(); ++i) {
      const auto& s = q.select[i];
      if (!s.expr) {
        if (!keys.count(s.var))
          fail(i, "variable ?" + s.var + " is projected but neither grouped nor aggregated");
        continue;
      }
      used.clear();
      varsOutsideAggregates(*s.expr, used);
      for (const std::string* v : used)
        if (!keys.count(*v))
          fail(i, "variable ?" + *v + " is used in the SELECT expression for ?" + s.var +
                      " but is neither grouped nor aggregated");
      keys.insert(s.var);
    }
  }

  [[noreturn]] void throwStatic(const std::string& msg) const { errorAt(tok_, msg); }

  // ---------------------------------------------------------------- graph patterns

  // [53] GroupGraphPattern ::= '{' ( SubSelect | GroupGraphPatternSub ) '}'
  GroupGraphPattern groupGraphPattern() {
    DepthGuard guard(*this);
    expect(TokenKind::LBrace);
    bool saveAgg = aggregatesAllowed_;
    aggregatesAllowed_ = false;
    GroupGraphPattern g;
    if (isKw("SELECT")) {
      g.elements.push_back(Element{SubSelectElement{Box<Query>(subSelect())}});
    } else {
      groupGraphPatternSub(g);
    }
    aggregatesAllowed_ = saveAgg;
    expect(TokenKind::RBrace, "'}' or a graph pattern");
    return g;
  }

  bool atTriplesStart() const {
    return is(TokenKind::Var) || atGraphTerm() || is(TokenKind::LBracket) || is(TokenKind::LParen);
  }

  // [54] GroupGraphPatternSub ::= TriplesBlock? ( GraphPatternNotTriples '.'? TriplesBlock? )*
  void groupGraphPatternSub(GroupGraphPattern& g) {
    // Consecutive triples blocks separated only by FILTERs form one BGP (for the blank node
    // label rule they share a block number).
    int lastTriplesIndex = -1;
    int lastBlock = 0;
    ChainGuard chain(*this);
    for (;;) {
      if (atTriplesStart()) {
        if (lastTriplesIndex < 0) lastBlock = ++blockCounter_;
        currentBlock_ = lastBlock;
        TriplesBlock* block = nullptr;
        if (lastTriplesIndex >= 0 &&
            static_cast<std::size_t>(lastTriplesIndex) + 1 == g.elements.size()) {
          block = &std::get<TriplesBlock>(g.elements.back().v);
        } else {
          chain.link();
          g.elements.push_back(Element{TriplesBlock{}});
          block = &std::get<TriplesBlock>(g.elements.back().v);
          lastTriplesIndex = static_cast<int>(g.elements.size()) - 1;
        }
        triplesBlock(block->triples);
        continue;
      }
      if (is(TokenKind::LBrace) || isKw("OPTIONAL") || isKw("MINUS") || isKw("GRAPH") ||
          isKw("SERVICE") || isKw("FILTER") || isKw("BIND") || isKw("VALUES")) {
        bool isFilter = isKw("FILTER");
        if (!isFilter) {
          lastTriplesIndex = -1;
          chain.link();
        }
        graphPatternNotTriples(g);
        accept(TokenKind::Dot);
        continue;
      }
      return;
    }
  }

  // [55] TriplesBlock ::= TriplesSameSubjectPath ( '.' TriplesBlock? )?
  void triplesBlock(std::vector<TriplePattern>& out) {
    for (;;) {
      triplesSameSubjectPath(out);
      if (!accept(TokenKind::Dot)) return;
      if (!atTriplesStart()) return;
    }
  }

  // [56] GraphPatternNotTriples ::= GroupOrUnionGraphPattern | OptionalGraphPattern |
  //      MinusGraphPattern | GraphGraphPattern | ServiceGraphPattern | Filter | Bind | InlineData
  void graphPatternNotTriples(GroupGraphPattern& g) {
    if (is(TokenKind::LBrace)) {
      g.elements.push_back(Element{groupOrUnionGraphPattern()});
    } else if (isKw("OPTIONAL")) {
      // [57] OptionalGraphPattern ::= 'OPTIONAL' GroupGraphPattern
      next();
      g.elements.push_back(Element{OptionalElement{groupGraphPattern()}});
    } else if (isKw("MINUS")) {
      // [66] MinusGraphPattern ::= 'MINUS' GroupGraphPattern
      next();
      g.elements.push_back(Element{MinusElement{groupGraphPattern()}});
    } else if (isKw("GRAPH")) {
      // [58] GraphGraphPattern ::= 'GRAPH' VarOrIri GroupGraphPattern
      next();
      GraphElement e;
      e.name = varOrIri();
      e.group = groupGraphPattern();
      g.elements.push_back(Element{std::move(e)});
    } else if (isKw("SERVICE")) {
      // [59] ServiceGraphPattern ::= 'SERVICE' 'SILENT'? VarOrIri GroupGraphPattern
      next();
      ServiceElement e;
      e.silent = acceptKw("SILENT");
      e.endpoint = varOrIri();
      const std::size_t start = tok_.offset;
      e.group = groupGraphPattern();
      e.text = servicePrologue() + "SELECT * WHERE " +
               std::string(lex_.source().substr(start, tok_.offset - start)) + "\n";
      g.elements.push_back(Element{std::move(e)});
    } else if (isKw("FILTER")) {
      // [68] Filter ::= 'FILTER' Constraint
      next();
      g.elements.push_back(Element{FilterElement{constraint()}});
    } else if (isKw("BIND")) {
      bind(g);
    } else if (isKw("VALUES")) {
      // [61] InlineData ::= 'VALUES' DataBlock
      next();
      g.elements.push_back(Element{ValuesElement{dataBlock()}});
    }
  }

  // [60] Bind ::= 'BIND' '(' Expression 'AS' Var ')'
  void bind(GroupGraphPattern& g) {
    next();
    expect(TokenKind::LParen);
    BindElement b;
    b.expr = expression();
    expectKw("AS");
    const Pos at = pos(tok_);
    b.var = var();
    expect(TokenKind::RParen);
    // §18.2.1: the variable must not be in scope from the preceding elements of the group.
    VarSet before;
    inScope(g, before);
    if (before.count(b.var))
      errorAt(at, "BIND assigns ?" + b.var + ", which is already in scope in this group");
    g.elements.push_back(Element{std::move(b)});
  }

  // [67] GroupOrUnionGraphPattern ::= GroupGraphPattern ( 'UNION' GroupGraphPattern )*
  UnionElement groupOrUnionGraphPattern() {
    UnionElement u;
    u.branches.push_back(groupGraphPattern());
    ChainGuard chain(*this);
    while (acceptKw("UNION")) {
      chain.link();
      u.branches.push_back(groupGraphPattern());
    }
    return u;
  }

  // [69] Constraint ::= BrackettedExpression | BuiltInCall | FunctionCall
  Expr constraint() {
    if (is(TokenKind::LParen)) return brackettedExpression();
    if (atIri()) return functionCall();
    if (is(TokenKind::Name)) return builtInCall();
    expected("'(', a built-in call or a function call");
  }

  // [70] FunctionCall ::= iri ArgList
  Expr functionCall() {
    Expr e;
    e.kind = ExprKind::Function;
    const Pos at = pos(tok_);
    e.name = iri();
    if (!is(TokenKind::LParen) && !is(TokenKind::Nil)) expected("'(' for a function call");
    argList(e);
    checkArity(e, at);
    return e;
  }

  // A registered extension function (expr/extension.h) called with a count outside its
  // arity; calls of unknown IRIs are expression errors when evaluated (§17.6).
  void checkArity(const Expr& e, const Pos& at) {
    const expr::ExtensionFunction* f = expr::FunctionRegistry::global().find(e.name);
    if (!f) return;
    const std::size_t n = e.args.size(), min = f->arity.min, max = f->arity.max;
    if (n >= min && (max == expr::kVariadic || n <= max)) return;
    std::string range = std::to_string(min);
    if (max == expr::kVariadic)
      range += " or more";
    else if (max != min)
      range += " to " + std::to_string(max);
    errorAt(at, "<" + e.name + "> takes " + range + " argument" + (max == 1 ? "" : "s") + ", not " +
                    std::to_string(n));
  }

  // [71] ArgList ::= NIL | '(' 'DISTINCT'? Expression ( ',' Expression )* ')'
  void argList(Expr& e) {
    if (accept(TokenKind::Nil)) return;
    expect(TokenKind::LParen);
    if (acceptKw("DISTINCT")) e.distinct = true;
    e.args.push_back(expression());
    while (accept(TokenKind::Comma)) e.args.push_back(expression());
    expect(TokenKind::RParen, "',' or ')'");
  }

  // [72] ExpressionList ::= NIL | '(' Expression ( ',' Expression )* ')'
  void expressionList(std::vector<Expr>& out) {
    if (accept(TokenKind::Nil)) return;
    expect(TokenKind::LParen, "'(' or '()'");
    out.push_back(expression());
    while (accept(TokenKind::Comma)) out.push_back(expression());
    expect(TokenKind::RParen, "',' or ')'");
  }

  // ---------------------------------------------------------------- triples

  // [73] ConstructTemplate ::= '{' ConstructTriples? '}'
  void constructTemplate(Query& q) {
    expect(TokenKind::LBrace);
    auto* saveScope = labelScope_;
    labelScope_ = nullptr;  // template labels are scoped to the template
    // [74] ConstructTriples ::= TriplesSameSubject ( '.' ConstructTriples? )?
    while (atTriplesStart()) {
      triplesSameSubject(q.constructTemplate);
      if (!accept(TokenKind::Dot)) break;
    }
    labelScope_ = saveScope;
    expect(TokenKind::RBrace, "'}' or a triple pattern");
  }

  // [52] TriplesTemplate ::= TriplesSameSubject ( '.' TriplesTemplate? )?
  void triplesTemplate(std::vector<TriplePattern>& out) {
    while (atTriplesStart()) {
      triplesSameSubject(out);
      if (!accept(TokenKind::Dot)) break;
    }
  }

  // [75] TriplesSameSubject ::= VarOrTerm PropertyListNotEmpty | TriplesNode PropertyList
  void triplesSameSubject(std::vector<TriplePattern>& out) { triplesSameSubjectImpl(out, false); }

  // [81] TriplesSameSubjectPath ::= VarOrTerm PropertyListPathNotEmpty | TriplesNodePath
  //      PropertyListPath
  void triplesSameSubjectPath(std::vector<TriplePattern>& out) {
    triplesSameSubjectImpl(out, true);
  }

  void triplesSameSubjectImpl(std::vector<TriplePattern>& out, bool paths) {
    if (is(TokenKind::LBracket) || is(TokenKind::LParen)) {
      Node s = triplesNode(out, paths);
      // [76] PropertyList ::= PropertyListNotEmpty?
      if (atVerbStart(paths)) propertyListNotEmpty(s, out, paths);
      return;
    }
    Node s = varOrTerm();
    if (!atVerbStart(paths)) expected("a predicate");
    propertyListNotEmpty(s, out, paths);
  }

  bool atVerbStart(bool paths) const {
    if (is(TokenKind::Var) || atIri() || isA()) return true;
    return paths && (is(TokenKind::Caret) || is(TokenKind::Bang) || is(TokenKind::LParen));
  }

  // [77] PropertyListNotEmpty ::= Verb ObjectList ( ';' ( Verb ObjectList )? )*
  // [83] PropertyListPathNotEmpty ::= ( VerbPath | VerbSimple ) ObjectListPath
  //      ( ';' ( ( VerbPath | VerbSimple ) ObjectList )? )*
  void propertyListNotEmpty(const Node& s, std::vector<TriplePattern>& out, bool paths) {
    for (;;) {
      Node p;
      Box<Path> path;
      verb(p, path, paths);
      objectList(s, p, path, out, paths);
      if (!is(TokenKind::Semicolon)) return;
      while (accept(TokenKind::Semicolon)) {
      }
      if (!atVerbStart(paths)) return;
    }
  }

  // [78] Verb ::= VarOrIri | 'a'   /   [84] VerbPath ::= Path, [85] VerbSimple ::= Var
  void verb(Node& p, Box<Path>& path, bool paths) {
    if (is(TokenKind::Var)) {
      p = varOrIri();
      return;
    }
    if (!paths) {
      if (isA()) {
        next();
        p = Node::iri(std::string(vocab::kRdfType));
        return;
      }
      p = Node::iri(iri());
      return;
    }
    Path pp = this->path();
    if (pp.kind == Path::Kind::Link) {
      p = Node::iri(std::move(pp.iri));
    } else {
      path = Box<Path>(std::move(pp));
    }
  }

  // [79] ObjectList ::= Object ( ',' Object )*   /   [86] ObjectListPath
  void objectList(const Node& s, const Node& p, const Box<Path>& path,
                  std::vector<TriplePattern>& out, bool paths) {
    for (;;) {
      // [80] Object ::= GraphNode   /   [87] ObjectPath ::= GraphNodePath
      Node o = graphNode(out, paths);
      out.push_back(TriplePattern{s, p, std::move(o), path});
      if (!accept(TokenKind::Comma)) return;
    }
  }

  // [104] GraphNode ::= VarOrTerm | TriplesNode   /   [105] GraphNodePath
  Node graphNode(std::vector<TriplePattern>& out, bool paths) {
    if (is(TokenKind::LBracket) || is(TokenKind::LParen)) return triplesNode(out, paths);
    return varOrTerm();
  }

  // [98] TriplesNode ::= Collection | BlankNodePropertyList   /   [100] TriplesNodePath
  Node triplesNode(std::vector<TriplePattern>& out, bool paths) {
    DepthGuard guard(*this);
    if (noBlankNodes_) errorAt(tok_, "blank nodes are not allowed in " + noBlankWhere_);
    if (is(TokenKind::LBracket)) return blankNodePropertyList(out, paths);
    return collection(out, paths);
  }

  // [99] BlankNodePropertyList ::= '[' PropertyListNotEmpty ']'
  Node blankNodePropertyList(std::vector<TriplePattern>& out, bool paths) {
    expect(TokenKind::LBracket);
    Node b = freshBlank();
    if (!atVerbStart(paths)) expected("a predicate in '[ ... ]'");
    propertyListNotEmpty(b, out, paths);
    expect(TokenKind::RBracket, "']'");
    return b;
  }

  // [102] Collection ::= '(' GraphNode+ ')'
  Node collection(std::vector<TriplePattern>& out, bool paths) {
    expect(TokenKind::LParen);
    std::vector<Node> items;
    do {
      items.push_back(graphNode(out, paths));
    } while (!is(TokenKind::RParen));
    next();
    Node head = freshBlank();
    Node cur = head;
    for (std::size_t i = 0; i < items.size(); ++i) {
      out.push_back(TriplePattern{cur, Node::iri(std::string(kRdfFirst)), std::move(items[i]), {}});
      Node rest = i + 1 < items.size() ? freshBlank() : Node::iri(std::string(kRdfNil));
      out.push_back(TriplePattern{cur, Node::iri(std::string(kRdfRest)), rest, {}});
      cur = std::move(rest);
    }
    return head;
  }

  // ---------------------------------------------------------------- property paths

  // [88] Path ::= PathAlternative
  Path path() { return pathAlternative(); }

  // [89] PathAlternative ::= PathSequence ( '|' PathSequence )*
  Path pathAlternative() {
    Path first = pathSequence();
    if (!is(TokenKind::Pipe)) return first;
    Path alt{Path::Kind::Alternative, {}, {}};
    alt.children.push_back(std::move(first));
    while (accept(TokenKind::Pipe)) alt.children.push_back(pathSequence());
    return alt;
  }

  // [90] PathSequence ::= PathEltOrInverse ( '/' PathEltOrInverse )*
  Path pathSequence() {
    Path first = pathEltOrInverse();
    if (!is(TokenKind::Slash)) return first;
    Path seq{Path::Kind::Sequence, {}, {}};
    seq.children.push_back(std::move(first));
    while (accept(TokenKind::Slash)) seq.children.push_back(pathEltOrInverse());
    return seq;
  }

  // [92] PathEltOrInverse ::= PathElt | '^' PathElt
  Path pathEltOrInverse() {
    if (accept(TokenKind::Caret)) return Path::unary(Path::Kind::Inverse, pathElt());
    return pathElt();
  }

  // [91] PathElt ::= PathPrimary PathMod?   [93] PathMod ::= '?' | '*' | '+'
  Path pathElt() {
    Path p = pathPrimary();
    if (accept(TokenKind::Question)) return Path::unary(Path::Kind::ZeroOrOne, std::move(p));
    if (accept(TokenKind::Star)) return Path::unary(Path::Kind::ZeroOrMore, std::move(p));
    if (accept(TokenKind::Plus)) return Path::unary(Path::Kind::OneOrMore, std::move(p));
    return p;
  }

  // [94] PathPrimary ::= iri | 'a' | '!' PathNegatedPropertySet | '(' Path ')'
  Path pathPrimary() {
    if (isA()) {
      next();
      return Path::link(std::string(vocab::kRdfType));
    }
    if (atIri()) return Path::link(iri());
    if (accept(TokenKind::Bang)) return pathNegatedPropertySet();
    if (accept(TokenKind::LParen)) {
      DepthGuard guard(*this);
      Path p = path();
      expect(TokenKind::RParen, "')' in a property path");
      return p;
    }
    expected("a property path");
  }

  // [95] PathNegatedPropertySet ::= PathOneInPropertySet | '(' ( PathOneInPropertySet
  //      ( '|' PathOneInPropertySet )* )? ')'
  Path pathNegatedPropertySet() {
    Path nps{Path::Kind::NegatedSet, {}, {}};
    if (accept(TokenKind::Nil)) return nps;
    if (accept(TokenKind::LParen)) {
      nps.children.push_back(pathOneInPropertySet());
      while (accept(TokenKind::Pipe)) nps.children.push_back(pathOneInPropertySet());
      expect(TokenKind::RParen, "'|' or ')' in a negated property set");
      return nps;
    }
    nps.children.push_back(pathOneInPropertySet());
    return nps;
  }

  // [96] PathOneInPropertySet ::= iri | 'a' | '^' ( iri | 'a' )
  Path pathOneInPropertySet() {
    bool inverse = accept(TokenKind::Caret);
    Path link;
    if (isA()) {
      next();
      link = Path::link(std::string(vocab::kRdfType));
    } else if (atIri()) {
      link = Path::link(iri());
    } else {
      expected("an IRI or 'a' in a negated property set");
    }
    return inverse ? Path::unary(Path::Kind::Inverse, std::move(link)) : link;
  }

  // ---------------------------------------------------------------- expressions

  // [110] Expression ::= ConditionalOrExpression
  Expr expression() {
    DepthGuard guard(*this);
    return conditionalOrExpression();
  }

  // [111] ConditionalOrExpression ::= ConditionalAndExpression ( '||' ConditionalAndExpression )*
  Expr conditionalOrExpression() {
    Expr e = conditionalAndExpression();
    ChainGuard chain(*this);
    while (accept(TokenKind::OrOr)) {
      chain.link();
      e = Expr::binary(ExprKind::Or, std::move(e), conditionalAndExpression());
    }
    return e;
  }

  // [112] ConditionalAndExpression ::= ValueLogical ( '&&' ValueLogical )*
  Expr conditionalAndExpression() {
    Expr e = relationalExpression();  // [113] ValueLogical ::= RelationalExpression
    ChainGuard chain(*this);
    while (accept(TokenKind::AndAnd)) {
      chain.link();
      e = Expr::binary(ExprKind::And, std::move(e), relationalExpression());
    }
    return e;
  }

  // [114] RelationalExpression ::= NumericExpression ( '=' NumericExpression | ... |
  //       'IN' ExpressionList | 'NOT' 'IN' ExpressionList )?
  Expr relationalExpression() {
    Expr e = additiveExpression();  // [115] NumericExpression ::= AdditiveExpression
    ExprKind k;
    switch (tok_.kind) {
      case TokenKind::Equal:
        k = ExprKind::Equal;
        break;
      case TokenKind::NotEqual:
        k = ExprKind::NotEqual;
        break;
      case TokenKind::Less:
        k = ExprKind::Less;
        break;
      case TokenKind::Greater:
        k = ExprKind::Greater;
        break;
      case TokenKind::LessEqual:
        k = ExprKind::LessEqual;
        break;
      case TokenKind::GreaterEqual:
        k = ExprKind::GreaterEqual;
        break;
      default:
        if (isKw("IN") || isKw("NOT")) {
          bool negated = isKw("NOT");
          next();
          if (negated) expectKw("IN");
          Expr r;
          r.kind = negated ? ExprKind::NotIn : ExprKind::In;
          r.args.push_back(std::move(e));
          expressionList(r.args);
          return r;
        }
        return e;
    }
    next();
    return Expr::binary(k, std::move(e), additiveExpression());
  }

  // [116] AdditiveExpression ::= MultiplicativeExpression ( '+' MultiplicativeExpression |
  //       '-' MultiplicativeExpression | ( NumericLiteralPositive | NumericLiteralNegative )
  //       ( ( '*' UnaryExpression ) | ( '/' UnaryExpression ) )* )*
  Expr additiveExpression() {
    Expr e = multiplicativeExpression();
    ChainGuard chain(*this);
    for (;;) {
      if (is(TokenKind::Plus) || is(TokenKind::Minus) || (atNumber() && tok_.signedNumber))
        chain.link();
      if (is(TokenKind::Plus) || is(TokenKind::Minus)) {
        ExprKind k = is(TokenKind::Plus) ? ExprKind::Add : ExprKind::Subtract;
        next();
        e = Expr::binary(k, std::move(e), multiplicativeExpression());
      } else if (atNumber() && tok_.signedNumber) {
        // "?x +1": the sign is the operator, the literal is unsigned.
        ExprKind k = tok_.text[0] == '+' ? ExprKind::Add : ExprKind::Subtract;
        Node n = numericLiteral();
        n.value.erase(0, 1);
        Expr rhs = Expr::constant(std::move(n));
        ChainGuard factors(*this);
        while (is(TokenKind::Star) || is(TokenKind::Slash)) {
          factors.link();
          ExprKind m = is(TokenKind::Star) ? ExprKind::Multiply : ExprKind::Divide;
          next();
          rhs = Expr::binary(m, std::move(rhs), unaryExpression());
        }
        e = Expr::binary(k, std::move(e), std::move(rhs));
      } else {
        return e;
      }
    }
  }

  // [117] MultiplicativeExpression ::= UnaryExpression ( '*' UnaryExpression | '/'
  //       UnaryExpression )*
  Expr multiplicativeExpression() {
    Expr e = unaryExpression();
    ChainGuard chain(*this);
    for (;;) {
      if (is(TokenKind::Star) || is(TokenKind::Slash)) {
        chain.link();
        ExprKind k = is(TokenKind::Star) ? ExprKind::Multiply : ExprKind::Divide;
        next();
        e = Expr::binary(k, std::move(e), unaryExpression());
      } else {
        return e;
      }
    }
  }

  // [118] UnaryExpression ::= '!' PrimaryExpression | '+' PrimaryExpression |
  //       '-' PrimaryExpression | PrimaryExpression
  Expr unaryExpression() {
    ExprKind k;
    if (is(TokenKind::Bang)) {
      k = ExprKind::Not;
    } else if (is(TokenKind::Plus)) {
      k = ExprKind::UnaryPlus;
    } else if (is(TokenKind::Minus)) {
      k = ExprKind::UnaryMinus;
    } else {
      return primaryExpression();
    }
    next();
    DepthGuard guard(*this);
    Expr e;
    e.kind = k;
    e.args.push_back(primaryExpression());
    return e;
  }

  // [119] PrimaryExpression ::= BrackettedExpression | BuiltInCall | iriOrFunction |
  //       RDFLiteral | NumericLiteral | BooleanLiteral | Var
  Expr primaryExpression() {
    switch (tok_.kind) {
      case TokenKind::LParen:
        return brackettedExpression();
      case TokenKind::Var:
        return Expr::variable(var());
      case TokenKind::String:
        return Expr::constant(rdfLiteral());
      case TokenKind::Integer:
      case TokenKind::Decimal:
      case TokenKind::Double:
        return Expr::constant(numericLiteral());
      case TokenKind::IriRef:
      case TokenKind::PNameLn:
      case TokenKind::PNameNs:
        return iriOrFunction();
      case TokenKind::Name:
        if (atBoolean()) return Expr::constant(booleanLiteral());
        return builtInCall();
      default:
        expected("an expression");
    }
  }

  // [120] BrackettedExpression ::= '(' Expression ')'
  Expr brackettedExpression() {
    expect(TokenKind::LParen);
    Expr e = expression();
    expect(TokenKind::RParen, "')'");
    return e;
  }

  // [128] iriOrFunction ::= iri ArgList?
  Expr iriOrFunction() {
    const Pos at = pos(tok_);
    std::string i = iri();
    if (is(TokenKind::LParen) || is(TokenKind::Nil)) {
      Expr e;
      e.kind = ExprKind::Function;
      e.name = std::move(i);
      argList(e);
      checkArity(e, at);
      return e;
    }
    return Expr::constant(Node::iri(std::move(i)));
  }

  // [121] BuiltInCall ::= Aggregate | 'STR' '(' Expression ')' | ... | ExistsFunc |
  //       NotExistsFunc   (also [122] RegexExpression, [123] SubstringExpression,
  //       [124] StrReplaceExpression)
  Expr builtInCall() {
    if (!is(TokenKind::Name)) expected("a built-in call");
    if (isAggregateName(tok_.text)) return aggregate();
    if (isKw("EXISTS")) return existsFunc();
    if (isKw("NOT")) return notExistsFunc();
    const expr::BuiltinSpec* b = expr::findBuiltin(tok_.text);
    if (!b) expected("an expression");
    Expr e;
    e.kind = ExprKind::Builtin;
    e.name = std::string(b->keyword);
    const std::string name(b->spelling);
    const Pos at = pos(tok_);
    next();
    switch (argShape(*b)) {
      case ArgShape::NilOnly:
        expect(TokenKind::Nil, "'()' after " + name);
        break;
      case ArgShape::ExprList:
        expressionList(e.args);
        break;
      case ArgShape::BoundVar:
        expect(TokenKind::LParen, "'(' after " + name);
        e.args.push_back(Expr::variable(var()));
        expect(TokenKind::RParen, "')'");
        break;
      case ArgShape::Optional:
        if (accept(TokenKind::Nil)) break;
        expect(TokenKind::LParen, "'(' or '()' after " + name);
        e.args.push_back(expression());
        expect(TokenKind::RParen, "')'");
        break;
      case ArgShape::Fixed: {
        expect(TokenKind::LParen, "'(' after " + name);
        e.args.push_back(expression());
        while (accept(TokenKind::Comma)) e.args.push_back(expression());
        const unsigned min = b->arity.min, max = b->arity.max;
        if (e.args.size() < min || e.args.size() > max)
          errorAt(at, name + " takes " + std::to_string(min) +
                          (max != min ? " to " + std::to_string(max) : std::string()) +
                          " arguments, not " + std::to_string(e.args.size()));
        expect(TokenKind::RParen, "')'");
        break;
      }
    }
    return e;
  }

  // [125] ExistsFunc ::= 'EXISTS' GroupGraphPattern
  Expr existsFunc() {
    expectKw("EXISTS");
    return existsPattern(ExprKind::Exists);
  }

  // [126] NotExistsFunc ::= 'NOT' 'EXISTS' GroupGraphPattern
  Expr notExistsFunc() {
    expectKw("NOT");
    expectKw("EXISTS");
    return existsPattern(ExprKind::NotExists);
  }

  Expr existsPattern(ExprKind k) {
    Expr e;
    e.kind = k;
    auto* saveScope = labelScope_;
    if (!labelScope_) labelScope_ = &patternLabels_;
    bool saveNoVar = noVariables_;
    noVariables_ = false;
    e.pattern = Box<GroupGraphPattern>(groupGraphPattern());
    noVariables_ = saveNoVar;
    labelScope_ = saveScope;
    return e;
  }

  // [127] Aggregate ::= 'COUNT' '(' 'DISTINCT'? ( '*' | Expression ) ')' | 'SUM' '(' ... ')'
  //       | ... | 'GROUP_CONCAT' '(' 'DISTINCT'? Expression ( ';' 'SEPARATOR' '=' String )? ')'
  Expr aggregate() {
    if (!aggregatesAllowed_)
      errorAt(tok_, "aggregate " + upper(tok_.text) +
                        " is allowed only in SELECT, HAVING and ORDER BY (and not nested)");
    Expr e;
    e.kind = ExprKind::Aggregate;
    e.name = upper(tok_.text);
    next();
    expect(TokenKind::LParen, "'(' after " + e.name);
    if (acceptKw("DISTINCT")) e.distinct = true;
    aggregatesAllowed_ = false;
    if (e.name == "COUNT" && accept(TokenKind::Star)) {
      e.star = true;
    } else {
      e.args.push_back(expression());
    }
    if (e.name == "GROUP_CONCAT" && accept(TokenKind::Semicolon)) {
      expectKw("SEPARATOR");
      expect(TokenKind::Equal, "'=' after SEPARATOR");
      if (!is(TokenKind::String)) expected("a string after SEPARATOR =");
      e.hasSeparator = true;
      e.separator = std::move(tok_.value);
      next();
    }
    aggregatesAllowed_ = true;
    expect(TokenKind::RParen, "')' closing " + e.name);
    return e;
  }

  // ---------------------------------------------------------------- update

  // [29] Update ::= Prologue ( Update1 ( ';' Update )? )?
  Update update() {
    Update u;
    prologue();
    while (!is(TokenKind::Eof)) {
      ++operationIndex_;
      u.operations.push_back(update1());
      if (!accept(TokenKind::Semicolon)) break;
      prologue();
    }
    return u;
  }

  // [30] Update1 ::= Load | Clear | Drop | Add | Move | Copy | Create | InsertData | DeleteData
  //      | DeleteWhere | Modify
  UpdateOperation update1() {
    if (isKw("LOAD")) return {load()};
    if (isKw("CLEAR")) return {clear()};
    if (isKw("DROP")) return {drop()};
    if (isKw("CREATE")) return {create()};
    if (isKw("ADD")) return {transfer(Transfer::Kind::Add)};
    if (isKw("MOVE")) return {transfer(Transfer::Kind::Move)};
    if (isKw("COPY")) return {transfer(Transfer::Kind::Copy)};
    if (isKw("INSERT")) {
      next();
      if (isKw("DATA")) return {insertData()};
      return {modify(std::nullopt, false)};
    }
    if (isKw("DELETE")) {
      next();
      if (isKw("DATA")) return {deleteData()};
      if (isKw("WHERE")) return {deleteWhere()};
      return {modify(std::nullopt, true)};
    }
    if (isKw("WITH")) {
      next();
      std::string with = iri();
      if (acceptKw("DELETE")) return {modify(std::move(with), true)};
      if (acceptKw("INSERT")) return {modify(std::move(with), false)};
      expected("DELETE or INSERT after WITH");
    }
    expected(
        "an update operation (LOAD, CLEAR, DROP, CREATE, ADD, MOVE, COPY, INSERT, DELETE "
        "or WITH)");
  }

  // [31] Load ::= 'LOAD' 'SILENT'? iri ( 'INTO' GraphRef )?
  Load load() {
    next();
    Load l;
    l.silent = acceptKw("SILENT");
    l.source = iri();
    if (acceptKw("INTO")) l.into = graphRef();
    return l;
  }

  // [32] Clear ::= 'CLEAR' 'SILENT'? GraphRefAll
  Clear clear() {
    next();
    Clear c;
    c.silent = acceptKw("SILENT");
    c.target = graphRefAll();
    return c;
  }

  // [33] Drop ::= 'DROP' 'SILENT'? GraphRefAll
  Drop drop() {
    next();
    Drop d;
    d.silent = acceptKw("SILENT");
    d.target = graphRefAll();
    return d;
  }

  // [34] Create ::= 'CREATE' 'SILENT'? GraphRef
  Create create() {
    next();
    Create c;
    c.silent = acceptKw("SILENT");
    c.graph = graphRef();
    return c;
  }

  // [35] Add / [36] Move / [37] Copy ::= 'ADD' 'SILENT'? GraphOrDefault 'TO' GraphOrDefault
  Transfer transfer(Transfer::Kind k) {
    next();
    Transfer t;
    t.kind = k;
    t.silent = acceptKw("SILENT");
    t.from = graphOrDefault();
    expectKw("TO");
    t.to = graphOrDefault();
    return t;
  }

  // [45] GraphOrDefault ::= 'DEFAULT' | 'GRAPH'? iri
  GraphTarget graphOrDefault() {
    GraphTarget g;
    if (acceptKw("DEFAULT")) return g;
    acceptKw("GRAPH");
    g.kind = GraphTarget::Kind::Graph;
    g.iri = iri();
    return g;
  }

  // [46] GraphRef ::= 'GRAPH' iri
  std::string graphRef() {
    expectKw("GRAPH");
    return iri();
  }

  // [47] GraphRefAll ::= GraphRef | 'DEFAULT' | 'NAMED' | 'ALL'
  GraphTarget graphRefAll() {
    GraphTarget g;
    if (acceptKw("DEFAULT")) {
      g.kind = GraphTarget::Kind::Default;
    } else if (acceptKw("NAMED")) {
      g.kind = GraphTarget::Kind::Named;
    } else if (acceptKw("ALL")) {
      g.kind = GraphTarget::Kind::All;
    } else if (isKw("GRAPH")) {
      g.kind = GraphTarget::Kind::Graph;
      g.iri = graphRef();
    } else {
      expected("GRAPH <iri>, DEFAULT, NAMED or ALL");
    }
    return g;
  }

  struct DataScope {
    Parser& p;
    bool saveVars, saveBlank;
    std::unordered_map<std::string, int>* saveScope;
    int saveBlock;
    DataScope(Parser& p, bool noVars, bool noBlank, const char* where)
        : p(p),
          saveVars(p.noVariables_),
          saveBlank(p.noBlankNodes_),
          saveScope(p.labelScope_),
          saveBlock(p.currentBlock_) {
      p.noVariables_ = noVars;
      p.noBlankNodes_ = noBlank;
      if (noVars) p.noVarWhere_ = where;
      if (noBlank) p.noBlankWhere_ = where;
      // Blank node labels of INSERT DATA belong to their operation: another operation of
      // the request must not reuse them. Template labels are per operation and solution.
      p.labelScope_ = noVars ? &p.templateLabels_ : nullptr;
      p.currentBlock_ = -p.operationIndex_;
    }
    ~DataScope() {
      p.noVariables_ = saveVars;
      p.noBlankNodes_ = saveBlank;
      p.labelScope_ = saveScope;
      p.currentBlock_ = saveBlock;
    }
  };

  // [38] InsertData ::= 'INSERT DATA' QuadData
  InsertData insertData() {
    expectKw("DATA");
    InsertData d;
    DataScope scope(*this, true, false, "INSERT DATA");
    quadData(d.quads);
    return d;
  }

  // [39] DeleteData ::= 'DELETE DATA' QuadData
  DeleteData deleteData() {
    expectKw("DATA");
    DeleteData d;
    DataScope scope(*this, true, true, "DELETE DATA");
    quadData(d.quads);
    return d;
  }

  // [40] DeleteWhere ::= 'DELETE WHERE' QuadPattern
  DeleteWhere deleteWhere() {
    expectKw("WHERE");
    DeleteWhere d;
    DataScope scope(*this, false, true, "DELETE WHERE");
    quadPattern(d.quads);
    return d;
  }

  // [41] Modify ::= ( 'WITH' iri )? ( DeleteClause InsertClause? | InsertClause ) UsingClause*
  //      'WHERE' GroupGraphPattern   (the WITH and the first DELETE/INSERT are consumed)
  Modify modify(std::optional<std::string> with, bool startsWithDelete) {
    Modify m;
    m.with = std::move(with);
    if (startsWithDelete) {
      // [42] DeleteClause ::= 'DELETE' QuadPattern
      m.hasDelete = true;
      {
        DataScope scope(*this, false, true, "a DELETE template");
        quadPattern(m.deleteTemplate);
      }
      if (acceptKw("INSERT")) startsWithDelete = false;
    }
    if (!startsWithDelete) {
      // [43] InsertClause ::= 'INSERT' QuadPattern
      m.hasInsert = true;
      DataScope scope(*this, false, false, "");
      quadPattern(m.insertTemplate);
    }
    // [44] UsingClause ::= 'USING' ( iri | 'NAMED' iri )
    while (acceptKw("USING")) {
      UsingClause u;
      u.named = acceptKw("NAMED");
      u.iri = iri();
      m.usingClauses.push_back(std::move(u));
    }
    expectKw("WHERE");
    labelScope_ = &patternLabels_;
    m.where = groupGraphPattern();
    labelScope_ = nullptr;
    return m;
  }

  // [48] QuadPattern ::= '{' Quads '}'   /   [49] QuadData ::= '{' Quads '}'
  void quadPattern(std::vector<QuadPattern>& out) {
    expect(TokenKind::LBrace, "'{'");
    quads(out);
    expect(TokenKind::RBrace, "'}' or a triple");
  }
  void quadData(std::vector<QuadPattern>& out) { quadPattern(out); }

  // [50] Quads ::= TriplesTemplate? ( QuadsNotTriples '.'? TriplesTemplate? )*
  void quads(std::vector<QuadPattern>& out) {
    std::vector<TriplePattern> triples;
    auto flush = [&](const std::optional<Node>& g) {
      out.reserve(out.size() + triples.size());
      for (auto& t : triples)
        out.push_back(QuadPattern{std::move(t.s), std::move(t.p), std::move(t.o), g});
      triples.clear();
    };
    for (;;) {
      if (atTriplesStart()) {
        triplesTemplate(triples);
        flush(std::nullopt);
        continue;
      }
      if (isKw("GRAPH")) {
        // [51] QuadsNotTriples ::= 'GRAPH' VarOrIri '{' TriplesTemplate? '}'
        next();
        std::optional<Node> g = varOrIri();
        expect(TokenKind::LBrace, "'{' after GRAPH name");
        triplesTemplate(triples);
        expect(TokenKind::RBrace, "'}' or a triple (GRAPH blocks cannot be nested)");
        flush(g);
        accept(TokenKind::Dot);
        continue;
      }
      return;
    }
  }

  // ---------------------------------------------------------------- state

  Lexer lex_;
  Token tok_;
  std::string base_;
  bool baseIsAbsolute_ = false;  // relative references resolve only against an absolute base
  std::unordered_map<std::string, std::string> prefixes_;

  unsigned anonCounter_ = 0;
  unsigned depth_ = 0;
  unsigned maxDepth_;
  std::optional<std::chrono::steady_clock::time_point> deadline_;
  std::uint64_t tokens_ = 0;
  bool aggregatesAllowed_ = false;
  bool noVariables_ = false;
  bool noBlankNodes_ = false;
  std::string noVarWhere_, noBlankWhere_;

  // Blank node label scoping: label -> block number (a BGP, or minus the update operation).
  std::unordered_map<std::string, int> patternLabels_;
  std::unordered_map<std::string, int> templateLabels_;
  std::unordered_map<std::string, int>* labelScope_ = nullptr;
  int currentBlock_ = 0;
  int blockCounter_ = 0;
  int operationIndex_ = 0;
};

}  // namespace

ast::Query parseQuery(std::string_view text, const Options& options) {
  Parser p(text, options);
  return p.parseQueryUnit();
}

ast::Update parseUpdate(std::string_view text, const Options& options) {
  Parser p(text, options);
  return p.parseUpdateUnit();
}

}  // namespace rkg::query::parse
