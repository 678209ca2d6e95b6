// SPDX-License-Identifier: MIT
// RdfWriter: line formats written directly, Turtle/TriG through serd's writer.
#include "storage/rdf_writer.h"

#include <serd/serd.h>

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
