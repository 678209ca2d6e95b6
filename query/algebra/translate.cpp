// SPDX-License-Identifier: MIT
// AST -> algebra translation (SPARQL 1.1 §18.2.2 graph patterns, §18.2.4-5 solution modifiers).
#include <string_view>
#include <unordered_set>

#include "query/algebra/algebra.h"

namespace rkg::query::algebra {

// ---------------------------------------------------------------- constructors

Op emptyBgp() { return Op{Bgp{}}; }

bool isEmptyBgp(const Op& op) { return op.is<Bgp>() && op.as<Bgp>().triples.empty(); }

Op join(Op left, Op right) {
  if (isEmptyBgp(left)) return right;
  if (isEmptyBgp(right)) return left;
  if (left.is<Bgp>() && right.is<Bgp>()) {
    auto& l = left.as<Bgp>().triples;
    auto& r = right.as<Bgp>().triples;
    l.insert(l.end(), std::make_move_iterator(r.begin()), std::make_move_iterator(r.end()));
    return left;
  }
  return Op{Join{std::move(left), std::move(right)}};
}

Op leftJoin(Op left, Op right, std::vector<Expr> filter) {
  return Op{LeftJoin{std::move(left), std::move(right), std::move(filter)}};
}

Op filter(std::vector<Expr> exprs, Op input) {
  if (exprs.empty()) return input;
  if (input.is<Filter>()) {
    auto& f = input.as<Filter>();
    f.exprs.insert(f.exprs.end(), std::make_move_iterator(exprs.begin()),
                   std::make_move_iterator(exprs.end()));
    return input;
  }
  return Op{Filter{std::move(exprs), std::move(input)}};
}

Op unionOf(Op left, Op right) { return Op{Union{std::move(left), std::move(right)}}; }

Op minus(Op left, Op right) { return Op{Minus{std::move(left), std::move(right)}}; }

Op extend(Op input, std::string var, Expr expr) {
  return Op{Extend{std::move(input), std::move(var), std::move(expr)}};
}

// ---------------------------------------------------------------- in-scope variables

namespace {

struct OrderedVars {
  std::vector<std::string> list;
  std::unordered_set<std::string> seen;
  void add(const std::string& v) {
    if (seen.insert(v).second) list.push_back(v);
  }
  void add(const Node& n) {
    if (n.isVar()) add(n.value);
  }
};

void collect(const Op& op, OrderedVars& out) {
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Bgp>) {
          for (const auto& t : x.triples) {
            out.add(t.s);
            out.add(t.p);
            out.add(t.o);
          }
        } else if constexpr (std::is_same_v<T, PathPattern>) {
          out.add(x.s);
          out.add(x.o);
        } else if constexpr (std::is_same_v<T, Join> || std::is_same_v<T, LeftJoin> ||
                             std::is_same_v<T, Union>) {
          collect(*x.left, out);
          collect(*x.right, out);
        } else if constexpr (std::is_same_v<T, Minus>) {
          collect(*x.left, out);
        } else if constexpr (std::is_same_v<T, Graph>) {
          out.add(x.name);
          collect(*x.input, out);
        } else if constexpr (std::is_same_v<T, Service>) {
          out.add(x.endpoint);
          collect(*x.input, out);
        } else if constexpr (std::is_same_v<T, Extend>) {
          collect(*x.input, out);
          out.add(x.var);
        } else if constexpr (std::is_same_v<T, Group>) {
          for (const auto& k : x.keys) {
            if (!k.var.empty()) {
              out.add(k.var);
            } else if (k.expr.kind == ExprKind::Variable) {
              out.add(k.expr.node.value);
            }
          }
          for (const auto& a : x.aggregates) out.add(a.var);
        } else if constexpr (std::is_same_v<T, Values>) {
          for (const auto& v : x.vars) out.add(v);
        } else if constexpr (std::is_same_v<T, Project>) {
          for (const auto& v : x.vars) out.add(v);
        } else if constexpr (std::is_same_v<T, Filter> || std::is_same_v<T, OrderBy> ||
                             std::is_same_v<T, Distinct> || std::is_same_v<T, Reduced> ||
                             std::is_same_v<T, Slice>) {
          collect(*x.input, out);
        }
      },
      op.v);
}

// prefix + number, built by appending (GCC 12 warns falsely on operator+ here at -O3).
std::string internalName(std::string_view prefix, unsigned n) {
  std::string s(prefix);
  s += std::to_string(n);
  return s;
}

bool isInternal(std::string_view var) { return !var.empty() && (var[0] == '?' || var[0] == '.'); }

// ---------------------------------------------------------------- translation

// Sequence paths up to this many steps become triples with fresh variables (§18.2.2.4).
constexpr std::size_t kExpandedSequenceSteps = 32;

class Translator {
 public:
  Op group(const ast::GroupGraphPattern& g) {
    std::vector<Expr> filters;
    Op body = groupBody(g, filters);
    return filter(std::move(filters), std::move(body));
  }

  // §18.2.2.6 Translate(GroupGraphPattern), with the group's own FILTERs returned apart:
  // OPTIONAL takes exactly those as its LeftJoin condition (a filter of a nested group stays
  // inside the right-hand side even though the empty-BGP join around it folds away).
  Op groupBody(const ast::GroupGraphPattern& g, std::vector<Expr>& filters) {
    if (g.elements.size() == 1 && std::holds_alternative<ast::SubSelectElement>(g.elements[0].v))
      return queryOp(*std::get<ast::SubSelectElement>(g.elements[0].v).query);
    Op result = emptyBgp();
    for (const auto& e : g.elements) {
      std::visit(
          [&](const auto& x) {
            using T = std::decay_t<decltype(x)>;
            if constexpr (std::is_same_v<T, ast::TriplesBlock>) {
              result = join(std::move(result), triples(x.triples));
            } else if constexpr (std::is_same_v<T, ast::OptionalElement>) {
              std::vector<Expr> condition;
              Op a = groupBody(x.group, condition);
              result = leftJoin(std::move(result), std::move(a), std::move(condition));
            } else if constexpr (std::is_same_v<T, ast::MinusElement>) {
              result = minus(std::move(result), group(x.group));
            } else if constexpr (std::is_same_v<T, ast::UnionElement>) {
              Op acc = group(x.branches[0]);
              for (std::size_t i = 1; i < x.branches.size(); ++i)
                acc = unionOf(std::move(acc), group(x.branches[i]));
              result = join(std::move(result), std::move(acc));
            } else if constexpr (std::is_same_v<T, ast::GraphElement>) {
              result = join(std::move(result), Op{Graph{x.name, group(x.group)}});
            } else if constexpr (std::is_same_v<T, ast::ServiceElement>) {
              result = join(std::move(result),
                            Op{Service{x.endpoint, x.silent, group(x.group), x.text}});
            } else if constexpr (std::is_same_v<T, ast::FilterElement>) {
              filters.push_back(expr(x.expr, nullptr));
            } else if constexpr (std::is_same_v<T, ast::BindElement>) {
              result = extend(std::move(result), x.var, expr(x.expr, nullptr));
            } else if constexpr (std::is_same_v<T, ast::ValuesElement>) {
              result = join(std::move(result), Op{Values{x.values.vars, x.values.rows}});
            } else if constexpr (std::is_same_v<T, ast::SubSelectElement>) {
              result = join(std::move(result), queryOp(*x.query));
            }
          },
          e.v);
    }
    return result;
  }

  // The WHERE clause plus solution modifiers of a (sub-)query (§18.2.4, §18.2.5).
  Op queryOp(const ast::Query& q) {
    Op g = q.hasWhere ? group(q.where) : emptyBgp();
    std::vector<AggregateBinding> aggs;
    std::vector<std::pair<std::string, Expr>> selectExprs;
    for (const auto& s : q.select)
      if (s.expr) selectExprs.emplace_back(s.var, expr(*s.expr, &aggs));
    std::vector<Expr> having;
    having.reserve(q.having.size());
    for (const auto& h : q.having) having.push_back(expr(h, &aggs));
    std::vector<OrderKey> order;
    order.reserve(q.orderBy.size());
    for (const auto& o : q.orderBy) order.push_back(OrderKey{expr(o.expr, &aggs), o.descending});

    if (!q.groupBy.empty() || !aggs.empty()) {
      Group grp;
      for (const auto& k : q.groupBy) grp.keys.push_back(GroupKey{expr(k.expr, nullptr), k.var});
      grp.aggregates = std::move(aggs);
      grp.input = std::move(g);
      g = Op{std::move(grp)};
    }
    g = filter(std::move(having), std::move(g));
    if (q.values) g = join(std::move(g), Op{Values{q.values->vars, q.values->rows}});

    std::vector<std::string> projection;
    if (q.form == ast::QueryForm::Select || q.form == ast::QueryForm::Describe) {
      if (q.selectStar || (q.form == ast::QueryForm::Describe && q.describeStar)) {
        for (auto& v : inScopeVariables(g))
          if (!isInternal(v)) projection.push_back(std::move(v));
      } else {
        for (const auto& s : q.select) projection.push_back(s.var);
      }
    }
    for (auto& [var, e] : selectExprs) g = extend(std::move(g), var, std::move(e));
    if (!order.empty()) g = Op{OrderBy{std::move(g), std::move(order)}};
    if (q.form == ast::QueryForm::Select)
      g = Op{Project{std::move(g), std::move(projection)}};
    else if (q.form == ast::QueryForm::Describe)
      describeStarVars_ = std::move(projection);
    if (q.distinct) g = Op{Distinct{std::move(g)}};
    if (q.reduced) g = Op{Reduced{std::move(g)}};
    if (q.limit || q.offset) g = Op{Slice{std::move(g), q.offset, q.limit}};
    return g;
  }

  // A triples block: triples and path patterns (§18.2.2.4), blank nodes as variables.
  Op triples(const std::vector<ast::TriplePattern>& ts) {
    Op result = emptyBgp();
    Bgp pending;
    auto flush = [&] {
      if (!pending.triples.empty()) {
        result = join(std::move(result), Op{std::move(pending)});
        pending = Bgp{};
      }
    };
    for (const auto& t : ts) {
      Node s = patternNode(t.s);
      Node o = patternNode(t.o);
      if (!t.path) {
        pending.triples.push_back(Triple{std::move(s), patternNode(t.p), std::move(o)});
        continue;
      }
      path(s, *t.path, o, pending, result, flush);
    }
    flush();
    return result;
  }

  template <class Flush>
  void path(const Node& s, const Path& p, const Node& o, Bgp& pending, Op& result, Flush& flush) {
    switch (p.kind) {
      case Path::Kind::Link:
        pending.triples.push_back(Triple{s, Node::iri(p.iri), o});
        return;
      case Path::Kind::Inverse:
        if (p.children[0].kind == Path::Kind::Link) {
          pending.triples.push_back(Triple{o, Node::iri(p.children[0].iri), s});
          return;
        }
        break;
      case Path::Kind::Sequence: {
        // One triple a step lets the optimizer order a short sequence; a long one (a row
        // slot for each of its thousands of fresh variables) is evaluated as a path, step by
        // step, with the same solutions.
        if (p.children.size() > kExpandedSequenceSteps) break;
        Node cur = s;
        for (std::size_t i = 0; i < p.children.size(); ++i) {
          Node nextNode = i + 1 < p.children.size() ? Node::var(internalName(".P", pathVar_++)) : o;
          path(cur, p.children[i], nextNode, pending, result, flush);
          cur = std::move(nextNode);
        }
        return;
      }
      default:
        break;
    }
    flush();
    result = join(std::move(result), Op{PathPattern{s, p, o}});
  }

  static Node patternNode(const Node& n) {
    if (n.isBlank()) {
      std::string name(1, '?');
      name += n.value;
      return Node::var(std::move(name));
    }
    return n;
  }

  Expr expr(const ast::Expr& e, std::vector<AggregateBinding>* aggs) {
    Expr r;
    r.kind = e.kind;
    r.distinct = e.distinct;
    r.star = e.star;
    r.hasSeparator = e.hasSeparator;
    r.node = e.node;
    r.name = e.name;
    r.separator = e.separator;
    r.args.reserve(e.args.size());
    for (const auto& a : e.args) r.args.push_back(expr(a, aggs));
    if (e.pattern) r.pattern = Box<Op>(group(*e.pattern));
    if (e.kind == ExprKind::Aggregate && aggs) {
      // identical aggregates share one binding
      std::string key = toSse(r);
      for (const auto& a : *aggs)
        if (toSse(a.aggregate) == key) return Expr::variable(a.var);
      std::string var = internalName(".", aggVar_++);
      aggs->push_back(AggregateBinding{var, std::move(r)});
      return Expr::variable(std::move(var));
    }
    return r;
  }

  std::vector<std::string> describeStarVars_;

 private:
  unsigned pathVar_ = 0;
  unsigned aggVar_ = 0;
};

std::vector<Triple> templateTriples(const std::vector<ast::TriplePattern>& ts) {
  std::vector<Triple> out;
  out.reserve(ts.size());
  for (const auto& t : ts) out.push_back(Triple{t.s, t.p, t.o});
  return out;
}

// The pattern of a quad block (DELETE WHERE): default-graph triples as a BGP, GRAPH blocks
// as Graph operators, in order.
Op quadsPattern(const std::vector<ast::QuadPattern>& quads) {
  Op result = emptyBgp();
  std::size_t i = 0;
  while (i < quads.size()) {
    const auto& g = quads[i].graph;
    Bgp bgp;
    while (i < quads.size() && quads[i].graph == g) {
      bgp.triples.push_back(Triple{Translator::patternNode(quads[i].s),
                                   Translator::patternNode(quads[i].p),
                                   Translator::patternNode(quads[i].o)});
      ++i;
    }
    Op part{std::move(bgp)};
    if (g) part = Op{Graph{*g, std::move(part)}};
    result = join(std::move(result), std::move(part));
  }
  return result;
}

}  // namespace

std::vector<std::string> inScopeVariables(const Op& op) {
  OrderedVars out;
  collect(op, out);
  return std::move(out.list);
}

Op translate(const ast::GroupGraphPattern& pattern) {
  Translator t;
  return t.group(pattern);
}

Query translate(const ast::Query& q) {
  Translator t;
  Query r;
  r.form = q.form;
  r.op = t.queryOp(q);
  r.from = q.from;
  r.fromNamed = q.fromNamed;
  r.baseIri = q.baseIri;
  if (q.form == ast::QueryForm::Construct)
    r.constructTemplate = templateTriples(q.constructTemplate);
  if (q.form == ast::QueryForm::Describe) {
    if (q.describeStar) {
      for (auto& v : t.describeStarVars_) r.describe.push_back(Node::var(std::move(v)));
    } else {
      r.describe = q.describe;
    }
  }
  return r;
}

Update translate(const ast::Update& u) {
  Update r;
  r.operations.reserve(u.operations.size());
  for (const auto& op : u.operations) {
    std::visit(
        [&](const auto& x) {
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, ast::Modify>) {
            Translator t;
            r.operations.push_back(UpdateOperation{Modify{
                x.with, x.deleteTemplate, x.insertTemplate, x.usingClauses, t.group(x.where)}});
          } else if constexpr (std::is_same_v<T, ast::DeleteWhere>) {
            r.operations.push_back(
                UpdateOperation{Modify{std::nullopt, x.quads, {}, {}, quadsPattern(x.quads)}});
          } else {
            r.operations.push_back(UpdateOperation{x});
          }
        },
        op.v);
  }
  return r;
}

}  // namespace rkg::query::algebra
