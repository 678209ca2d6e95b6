// SPDX-License-Identifier: MIT
// Canonical S-expression (SSE) printing of algebra operators, expressions and terms.
#include <string_view>

#include "query/algebra/algebra.h"

namespace rkg::query::algebra {

namespace {

namespace vocab = rkg::storage::vocab;

bool allDigits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

std::string_view unsign(std::string_view s) {
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) s.remove_prefix(1);
  return s;
}

// True when `lex` is written the way Turtle writes a bare literal of datatype `dt`.
bool isShortForm(std::string_view lex, std::string_view dt) {
  if (dt == vocab::kXsdInteger) return allDigits(unsign(lex));
  if (dt == vocab::kXsdDecimal) {
    std::string_view s = unsign(lex);
    auto dot = s.find('.');
    if (dot == std::string_view::npos) return false;
    return (dot == 0 || allDigits(s.substr(0, dot))) && allDigits(s.substr(dot + 1));
  }
  if (dt == vocab::kXsdDouble) {
    std::string_view s = unsign(lex);
    auto e = s.find_first_of("eE");
    if (e == std::string_view::npos) return false;
    std::string_view mant = s.substr(0, e), exp = unsign(s.substr(e + 1));
    if (!allDigits(exp)) return false;
    auto dot = mant.find('.');
    if (dot == std::string_view::npos) return allDigits(mant);
    std::string_view a = mant.substr(0, dot), b = mant.substr(dot + 1);
    return (a.empty() || allDigits(a)) && (b.empty() || allDigits(b)) && !(a.empty() && b.empty());
  }
  if (dt == vocab::kXsdBoolean) return lex == "true" || lex == "false";
  return false;
}

void appendNode(std::string& out, const Node& n) {
  switch (n.kind) {
    case Node::Kind::Var:
      out += '?';
      out += n.value;
      return;
    case Node::Kind::Literal:
      if (n.lang.empty() && isShortForm(n.value, n.datatype)) {
        out += n.value;
        return;
      }
      [[fallthrough]];
    default:
      storage::appendNTriples(out, n.termView());
  }
}

void appendPath(std::string& out, const Path& p) {
  auto children = [&](std::string_view name) {
    out += '(';
    out += name;
    for (const auto& c : p.children) {
      out += ' ';
      appendPath(out, c);
    }
    out += ')';
  };
  switch (p.kind) {
    case Path::Kind::Link:
      storage::appendNTriples(out, storage::TermView{storage::TermKind::Iri, p.iri, {}, {}});
      return;
    case Path::Kind::Inverse:
      return children("reverse");
    case Path::Kind::Sequence:
      return children("seq");
    case Path::Kind::Alternative:
      return children("alt");
    case Path::Kind::ZeroOrMore:
      return children("path*");
    case Path::Kind::OneOrMore:
      return children("path+");
    case Path::Kind::ZeroOrOne:
      return children("path?");
    case Path::Kind::NegatedSet:
      return children("notoneof");
  }
}

std::string_view opName(ExprKind k) {
  switch (k) {
    case ExprKind::Or:
      return "||";
    case ExprKind::And:
      return "&&";
    case ExprKind::Equal:
      return "=";
    case ExprKind::NotEqual:
      return "!=";
    case ExprKind::Less:
      return "<";
    case ExprKind::Greater:
      return ">";
    case ExprKind::LessEqual:
      return "<=";
    case ExprKind::GreaterEqual:
      return ">=";
    case ExprKind::In:
      return "in";
    case ExprKind::NotIn:
      return "notin";
    case ExprKind::Add:
      return "+";
    case ExprKind::Subtract:
      return "-";
    case ExprKind::Multiply:
      return "*";
    case ExprKind::Divide:
      return "/";
    case ExprKind::UnaryPlus:
      return "+";
    case ExprKind::UnaryMinus:
      return "-";
    case ExprKind::Not:
      return "!";
    case ExprKind::Exists:
      return "exists";
    case ExprKind::NotExists:
      return "notexists";
    default:
      return "?";
  }
}

void appendOp(std::string& out, const Op& op, int indent);

void appendLower(std::string& out, std::string_view s) {
  for (char c : s) out += (c >= 'A' && c <= 'Z') ? static_cast<char>(c + 32) : c;
}

void appendExpr(std::string& out, const Expr& e, int indent) {
  switch (e.kind) {
    case ExprKind::Constant:
    case ExprKind::Variable:
      appendNode(out, e.node);
      return;
    case ExprKind::Builtin:
    case ExprKind::Function:
    case ExprKind::Aggregate:
      out += '(';
      if (e.kind == ExprKind::Function) {
        storage::appendNTriples(out, storage::TermView{storage::TermKind::Iri, e.name, {}, {}});
      } else {
        appendLower(out, e.name);
      }
      if (e.distinct) out += " distinct";
      if (e.hasSeparator) {
        out += " (separator ";
        storage::appendNTriples(
            out, storage::TermView{storage::TermKind::Literal, e.separator, vocab::kXsdString, {}});
        out += ')';
      }
      break;
    case ExprKind::Exists:
    case ExprKind::NotExists:
      out += '(';
      out += opName(e.kind);
      out += '\n';
      out.append(static_cast<std::size_t>(indent + 2), ' ');
      appendOp(out, *e.pattern, indent + 2);
      out += ')';
      return;
    default:
      out += '(';
      out += opName(e.kind);
      break;
  }
  for (const auto& a : e.args) {
    out += ' ';
    appendExpr(out, a, indent);
  }
  out += ')';
}

void appendExprList(std::string& out, const std::vector<Expr>& es, int indent) {
  if (es.size() == 1) return appendExpr(out, es[0], indent);
  out += "(exprlist";
  for (const auto& e : es) {
    out += ' ';
    appendExpr(out, e, indent);
  }
  out += ')';
}

void appendTriple(std::string& out, const Triple& t) {
  out += "(triple ";
  appendNode(out, t.s);
  out += ' ';
  appendNode(out, t.p);
  out += ' ';
  appendNode(out, t.o);
  out += ')';
}

void newline(std::string& out, int indent) {
  out += '\n';
  out.append(static_cast<std::size_t>(indent), ' ');
}

void appendVars(std::string& out, const std::vector<std::string>& vars) {
  out += '(';
  for (std::size_t i = 0; i < vars.size(); ++i) {
    if (i) out += ' ';
    out += '?';
    out += vars[i];
  }
  out += ')';
}

void appendOp(std::string& out, const Op& op, int indent) {
  auto child = [&](const Box<Op>& c) {
    newline(out, indent + 2);
    appendOp(out, *c, indent + 2);
  };
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Bgp>) {
          out += "(bgp";
          for (const auto& t : x.triples) {
            newline(out, indent + 2);
            appendTriple(out, t);
          }
          out += ')';
        } else if constexpr (std::is_same_v<T, PathPattern>) {
          out += "(path ";
          appendNode(out, x.s);
          out += ' ';
          appendPath(out, x.path);
          out += ' ';
          appendNode(out, x.o);
          out += ')';
        } else if constexpr (std::is_same_v<T, Join>) {
          out += "(join";
          child(x.left);
          child(x.right);
          out += ')';
        } else if constexpr (std::is_same_v<T, LeftJoin>) {
          out += "(leftjoin";
          child(x.left);
          child(x.right);
          if (!x.filter.empty()) {
            newline(out, indent + 2);
            appendExprList(out, x.filter, indent + 2);
          }
          out += ')';
        } else if constexpr (std::is_same_v<T, Filter>) {
          out += "(filter ";
          appendExprList(out, x.exprs, indent + 2);
          child(x.input);
          out += ')';
        } else if constexpr (std::is_same_v<T, Union>) {
          out += "(union";
          child(x.left);
          child(x.right);
          out += ')';
        } else if constexpr (std::is_same_v<T, Minus>) {
          out += "(minus";
          child(x.left);
          child(x.right);
          out += ')';
        } else if constexpr (std::is_same_v<T, Graph>) {
          out += "(graph ";
          appendNode(out, x.name);
          child(x.input);
          out += ')';
        } else if constexpr (std::is_same_v<T, Service>) {
          out += x.silent ? "(service silent " : "(service ";
          appendNode(out, x.endpoint);
          child(x.input);
          out += ')';
        } else if constexpr (std::is_same_v<T, Extend>) {
          out += "(extend ((?";
          out += x.var;
          out += ' ';
          appendExpr(out, x.expr, indent + 2);
          out += "))";
          child(x.input);
          out += ')';
        } else if constexpr (std::is_same_v<T, Group>) {
          out += "(group (";
          for (std::size_t i = 0; i < x.keys.size(); ++i) {
            if (i) out += ' ';
            if (x.keys[i].var.empty()) {
              appendExpr(out, x.keys[i].expr, indent + 2);
            } else {
              out += "(?";
              out += x.keys[i].var;
              out += ' ';
              appendExpr(out, x.keys[i].expr, indent + 2);
              out += ')';
            }
          }
          out += ')';
          if (!x.aggregates.empty()) {
            out += " (";
            for (std::size_t i = 0; i < x.aggregates.size(); ++i) {
              if (i) out += ' ';
              out += "(?";
              out += x.aggregates[i].var;
              out += ' ';
              appendExpr(out, x.aggregates[i].aggregate, indent + 2);
              out += ')';
            }
            out += ')';
          }
          child(x.input);
          out += ')';
        } else if constexpr (std::is_same_v<T, Values>) {
          out += "(table (vars";
          for (const auto& v : x.vars) {
            out += " ?";
            out += v;
          }
          out += ')';
          for (const auto& row : x.rows) {
            newline(out, indent + 2);
            out += "(row";
            for (std::size_t i = 0; i < row.size(); ++i) {
              if (!row[i]) continue;
              out += " [?";
              out += x.vars[i];
              out += ' ';
              appendNode(out, Node::fromTerm(*row[i]));
              out += ']';
            }
            out += ')';
          }
          out += ')';
        } else if constexpr (std::is_same_v<T, OrderBy>) {
          out += "(order (";
          for (std::size_t i = 0; i < x.keys.size(); ++i) {
            if (i) out += ' ';
            if (x.keys[i].descending) out += "(desc ";
            appendExpr(out, x.keys[i].expr, indent + 2);
            if (x.keys[i].descending) out += ')';
          }
          out += ')';
          child(x.input);
          out += ')';
        } else if constexpr (std::is_same_v<T, Project>) {
          out += "(project ";
          appendVars(out, x.vars);
          child(x.input);
          out += ')';
        } else if constexpr (std::is_same_v<T, Distinct>) {
          out += "(distinct";
          child(x.input);
          out += ')';
        } else if constexpr (std::is_same_v<T, Reduced>) {
          out += "(reduced";
          child(x.input);
          out += ')';
        } else if constexpr (std::is_same_v<T, Slice>) {
          out += "(slice ";
          out += x.offset ? std::to_string(*x.offset) : "_";
          out += ' ';
          out += x.limit ? std::to_string(*x.limit) : "_";
          child(x.input);
          out += ')';
        }
      },
      op.v);
}

void appendQuads(std::string& out, std::string_view name, const std::vector<ast::QuadPattern>& qs,
                 int indent) {
  newline(out, indent);
  out += '(';
  out += name;
  for (const auto& q : qs) {
    newline(out, indent + 2);
    if (q.graph) {
      out += "(quad ";
      appendNode(out, *q.graph);
      out += ' ';
    } else {
      out += "(triple ";
    }
    appendNode(out, q.s);
    out += ' ';
    appendNode(out, q.p);
    out += ' ';
    appendNode(out, q.o);
    out += ')';
  }
  out += ')';
}

void appendTarget(std::string& out, const ast::GraphTarget& t) {
  switch (t.kind) {
    case ast::GraphTarget::Kind::Default:
      out += "default";
      return;
    case ast::GraphTarget::Kind::Named:
      out += "named";
      return;
    case ast::GraphTarget::Kind::All:
      out += "all";
      return;
    case ast::GraphTarget::Kind::Graph:
      appendNode(out, Node::iri(t.iri));
      return;
  }
}

}  // namespace

std::string toSse(const Op& op) {
  std::string out;
  appendOp(out, op, 0);
  return out;
}

std::string toSse(const Expr& e) {
  std::string out;
  appendExpr(out, e, 0);
  return out;
}

std::string toSse(const Node& n) {
  std::string out;
  appendNode(out, n);
  return out;
}

std::string toSse(const Query& q) {
  std::string out;
  int indent = 0;
  int close = 0;
  auto open = [&](std::string_view head) {
    out += '(';
    out += head;
    ++close;
    indent += 2;
  };
  switch (q.form) {
    case ast::QueryForm::Select:
      break;
    case ast::QueryForm::Ask:
      open("ask");
      break;
    case ast::QueryForm::Construct:
      open("construct");
      newline(out, indent);
      out += "(template";
      for (const auto& t : q.constructTemplate) {
        newline(out, indent + 2);
        appendTriple(out, t);
      }
      out += ')';
      break;
    case ast::QueryForm::Describe:
      open("describe (");
      for (std::size_t i = 0; i < q.describe.size(); ++i) {
        if (i) out += ' ';
        appendNode(out, q.describe[i]);
      }
      out += ')';
      break;
  }
  if (!q.from.empty() || !q.fromNamed.empty()) {
    if (close) newline(out, indent);
    out += "(dataset (";
    bool first = true;
    for (const auto& g : q.from) {
      if (!first) out += ' ';
      first = false;
      out += "(default <" + g + ">)";
    }
    for (const auto& g : q.fromNamed) {
      if (!first) out += ' ';
      first = false;
      out += "(named <" + g + ">)";
    }
    out += ')';
    ++close;
    indent += 2;
  }
  if (close) newline(out, indent);
  appendOp(out, q.op, indent);
  out.append(static_cast<std::size_t>(close), ')');
  return out;
}

std::string toSse(const Update& u) {
  std::string out = "(update";
  for (const auto& op : u.operations) {
    newline(out, 2);
    std::visit(
        [&](const auto& x) {
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, ast::Load>) {
            out += x.silent ? "(load silent <" : "(load <";
            out += x.source + ">";
            if (x.into) out += " <" + *x.into + ">";
            out += ')';
          } else if constexpr (std::is_same_v<T, ast::Clear> || std::is_same_v<T, ast::Drop>) {
            out += std::is_same_v<T, ast::Clear> ? "(clear " : "(drop ";
            if (x.silent) out += "silent ";
            appendTarget(out, x.target);
            out += ')';
          } else if constexpr (std::is_same_v<T, ast::Create>) {
            out += x.silent ? "(create silent <" : "(create <";
            out += x.graph + ">)";
          } else if constexpr (std::is_same_v<T, ast::Transfer>) {
            out += x.kind == ast::Transfer::Kind::Add    ? "(add "
                   : x.kind == ast::Transfer::Kind::Move ? "(move "
                                                         : "(copy ";
            if (x.silent) out += "silent ";
            appendTarget(out, x.from);
            out += ' ';
            appendTarget(out, x.to);
            out += ')';
          } else if constexpr (std::is_same_v<T, ast::InsertData> ||
                               std::is_same_v<T, ast::DeleteData>) {
            out += std::is_same_v<T, ast::InsertData> ? "(insertdata" : "(deletedata";
            for (const auto& q : x.quads) {
              newline(out, 4);
              if (q.graph) {
                out += "(quad ";
                appendNode(out, *q.graph);
                out += ' ';
              } else {
                out += "(triple ";
              }
              appendNode(out, q.s);
              out += ' ';
              appendNode(out, q.p);
              out += ' ';
              appendNode(out, q.o);
              out += ')';
            }
            out += ')';
          } else if constexpr (std::is_same_v<T, Modify>) {
            out += "(modify";
            if (x.with) out += " (with <" + *x.with + ">)";
            for (const auto& u2 : x.usingClauses)
              out += (u2.named ? " (using named <" : " (using <") + u2.iri + ">)";
            if (!x.deleteTemplate.empty()) appendQuads(out, "delete", x.deleteTemplate, 4);
            if (!x.insertTemplate.empty()) appendQuads(out, "insert", x.insertTemplate, 4);
            newline(out, 4);
            appendOp(out, x.where, 4);
            out += ')';
          }
        },
        op.v);
  }
  out += ')';
  return out;
}

}  // namespace rkg::query::algebra
