// SPDX-License-Identifier: MIT
// RdfWriter: line formats written directly, Turtle/TriG through serd's writer.
#include "storage/rdf_writer.h"

#include <serd/serd.h>

#include <algorithm>

namespace rkg::storage {

namespace {

size_t appendSink(const void* buf, size_t len, void* stream) {
  static_cast<std::string*>(stream)->append(static_cast<const char*>(buf), len);
  return len;
}

const uint8_t* u8(std::string_view s) { return reinterpret_cast<const uint8_t*>(s.data()); }

SerdNode node(SerdType type, std::string_view s) {
  return serd_node_from_substring(type, u8(s), s.size());
}

bool digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

/// Whether serd's Turtle writer would write this literal bare (as 5, true, 1.5) although its
/// lexical form is not Turtle's INTEGER, BOOLEAN or DECIMAL: serd 0.30 writes every
/// xsd:integer and xsd:boolean bare, and every xsd:decimal with an inner '.', unchecked, so
/// "01x"^^xsd:integer came out as 01x, which nothing can read back.
bool serdWouldBreak(std::string_view lex, std::string_view datatype) {
  constexpr std::string_view kXsd = "http://www.w3.org/2001/XMLSchema#";
  if (!datatype.starts_with(kXsd)) return false;
  const std::string_view type = datatype.substr(kXsd.size());
  std::string_view unsigned_ = lex;
  if (!unsigned_.empty() && (unsigned_[0] == '+' || unsigned_[0] == '-'))
    unsigned_.remove_prefix(1);
  if (type == "integer") return !digits(unsigned_);
  if (type == "boolean") return lex != "true" && lex != "false";
  if (type == "decimal") {
    const auto dot = lex.find('.');
    if (dot == std::string_view::npos || lex.back() == '.') return false;  // written quoted
    const auto udot = unsigned_.find('.');
    const std::string_view whole = unsigned_.substr(0, udot);
    return (!whole.empty() && !digits(whole)) || !digits(unsigned_.substr(udot + 1));
  }
  return false;
}

}  // namespace

struct RdfWriter::Serd {
  SerdEnv* env = nullptr;
  SerdWriter* writer = nullptr;
  // serd needs NUL-terminated copies of the nodes it is given.
  std::string scratch[6];
  ~Serd() {
    if (writer) serd_writer_free(writer);
    if (env) serd_env_free(env);
  }
};

namespace {
// Output goes out in chunks of about this size. The buffer is reserved once: grown by
// doubling it was copied on the way and reached 128 KiB, glibc's mmap threshold, so every
// answer past 64 KiB touched freshly mapped pages (rkgd, q07: 27 page faults an answer).
constexpr std::size_t kChunkBytes = 64u << 10;
constexpr std::size_t kLineSlack = 4u << 10;
}  // namespace

RdfWriter::RdfWriter(RdfSyntax syntax, Output out, const Prefixes& prefixes)
    : syntax_(syntax), out_(std::move(out)) {
  buf_.reserve(kChunkBytes + kLineSlack);
  if (syntax_ == RdfSyntax::Turtle || syntax_ == RdfSyntax::TriG) {
    serd_ = std::make_unique<Serd>();
    serd_->env = serd_env_new(nullptr);
    serd_->writer =
        serd_writer_new(syntax_ == RdfSyntax::TriG ? SERD_TRIG : SERD_TURTLE,
                        static_cast<SerdStyle>(SERD_STYLE_ABBREVIATED | SERD_STYLE_CURIED),
                        serd_->env, nullptr, appendSink, &buf_);
    for (const auto& [name, iri] : prefixes) {
      SerdNode n = serd_node_from_string(SERD_LITERAL, u8(name.c_str()));
      SerdNode i = serd_node_from_string(SERD_URI, u8(iri.c_str()));
      serd_writer_set_prefix(serd_->writer, &n, &i);
    }
  }
}

RdfWriter::~RdfWriter() {
  try {
    finish();
  } catch (...) {
  }
}

void RdfWriter::write(const TermView& s, const TermView& p, const TermView& o, const TermView& g) {
  if (!serd_) {
    appendNTriples(buf_, s);
    buf_ += ' ';
    appendNTriples(buf_, p);
    buf_ += ' ';
    appendNTriples(buf_, o);
    if (syntax_ == RdfSyntax::NQuads && !g.value.empty()) {
      buf_ += ' ';
      appendNTriples(buf_, g);
    }
    buf_ += " .\n";
  } else {
    auto& sc = serd_->scratch;
    auto mk = [&](const TermView& t, int slot) {
      sc[slot].assign(t.value);
      SerdType type = t.kind == TermKind::Iri     ? SERD_URI
                      : t.kind == TermKind::Blank ? SERD_BLANK
                                                  : SERD_LITERAL;
      return node(type, sc[slot]);
    };
    // serd also cuts a term at a NUL character (U+0000, which "\u0000" in a document gives).
    auto hasNul = [](const TermView& t) {
      return t.value.find('\0') != std::string_view::npos ||
             t.datatype.find('\0') != std::string_view::npos;
    };
    if ((o.kind == TermKind::Literal && o.lang.empty() && serdWouldBreak(o.value, o.datatype)) ||
        hasNul(s) || hasNul(p) || hasNul(o) || hasNul(g)) {
      // Ends serd's abbreviated statement (and graph), then this one in N-Triples form, which
      // Turtle and TriG read as written; serd starts afresh at the next statement.
      serd_writer_finish(serd_->writer);
      const bool inGraph = syntax_ == RdfSyntax::TriG && !g.value.empty();
      if (inGraph) {
        appendNTriples(buf_, g);
        buf_ += " { ";
      }
      for (const TermView* t : {&s, &p, &o}) {
        appendNTriples(buf_, *t);
        buf_ += ' ';
      }
      buf_ += inGraph ? ". }\n" : ".\n";
      if (buf_.size() >= kChunkBytes) flush();
      return;
    }
    SerdNode sn = mk(s, 0), pn = mk(p, 1), on = mk(o, 2);
    SerdNode dn = SERD_NODE_NULL, ln = SERD_NODE_NULL, gn = SERD_NODE_NULL;
    if (o.kind == TermKind::Literal) {
      if (!o.lang.empty()) {
        sc[3].assign(o.lang);
        ln = node(SERD_LITERAL, sc[3]);
      } else if (!o.datatype.empty() && o.datatype != vocab::kXsdString) {
        sc[3].assign(o.datatype);
        dn = node(SERD_URI, sc[3]);
      }
    }
    if (syntax_ == RdfSyntax::TriG && !g.value.empty()) gn = mk(g, 4);
    serd_writer_write_statement(serd_->writer, 0, gn.buf ? &gn : nullptr, &sn, &pn, &on,
                                dn.buf ? &dn : nullptr, ln.buf ? &ln : nullptr);
  }
  if (buf_.size() >= kChunkBytes) flush();
}

void RdfWriter::flush() {
  if (!buf_.empty()) {
    out_(buf_);
    buf_.clear();
  }
}

void RdfWriter::finish() {
  if (finished_) return;
  finished_ = true;
  if (serd_) serd_writer_finish(serd_->writer);
  flush();
}

}  // namespace rkg::storage
