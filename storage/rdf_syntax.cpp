// SPDX-License-Identifier: MIT
// serd-based parsing of N-Triples/N-Quads/Turtle/TriG into term views, and serialization.
#include "storage/rdf_syntax.h"

#include "storage/iri.h"

#include <serd/serd.h>

#include <algorithm>
#include <cstdarg>
#include <cstring>
#include <exception>
#include <memory>
#include <optional>
#include <vector>

namespace rkg::storage {

namespace {

std::string_view lower(std::string_view s, std::string& buf) {
  buf.assign(s);
  std::transform(buf.begin(), buf.end(), buf.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return buf;
}

bool endsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

SerdSyntax toSerd(RdfSyntax s) {
  switch (s) {
    case RdfSyntax::NTriples:
      return SERD_NTRIPLES;
    case RdfSyntax::NQuads:
      return SERD_NQUADS;
    case RdfSyntax::Turtle:
      return SERD_TURTLE;
    case RdfSyntax::TriG:
      return SERD_TRIG;
  }
  return SERD_TURTLE;
}

std::string_view view(const SerdNode* n) {
  return n ? std::string_view(reinterpret_cast<const char*>(n->buf), n->n_bytes)
           : std::string_view();
}

/// Counts the nesting of `[`, `(` and `{` in Turtle or TriG text fed to it in pieces, skipping
/// what serd does not read as structure: IRIs, strings (short and long, with escapes),
/// comments and escaped characters in names. Where the lexing is unsure (text serd would
/// refuse anyway, such as an IRI with a space) it goes back to counting: it may count too
/// much in invalid input, never too little in input serd reads on.
///
/// With an output it also copies the text for serd, repairing what serd 0.30.16 misreads: in a
/// long string, an escape right after one quote (`"""a"\u0041"""`, `"""a"\\b"""`) is kept as
/// written (backslash and all) instead of decoded. The quote is written `\"` there (the same
/// character), so serd decodes the escape after it.
class NestingScanner {
 public:
  explicit NestingScanner(unsigned maxDepth) : max_(maxDepth) {}

  /// Scans the next piece, appending the text for serd to `out` if given; false once the
  /// nesting went past the limit (then see error()).
  bool feed(const char* p, std::size_t n, std::string* out = nullptr) {
    out_ = out;
    for (std::size_t i = 0; i < n && !failed_; ++i) {
      step(p[i]);
      if (out_) out_->push_back(p[i]);
    }
    return !failed_;
  }
  bool failed() const { return failed_; }
  /// Whether the last byte given may still be rewritten (a quote inside a long string): a
  /// streaming caller holds it back.
  bool undecided() const { return state_ == State::LongQuote1; }
  SyntaxError error() const {
    return SyntaxError("nesting of [ ], ( ) and { } deeper than the limit max-nesting-depth (" +
                           std::to_string(max_) + ")",
                       line_, column_);
  }

 private:
  enum class State {
    Code,
    Escape,
    Comment,
    Iri,
    Quote1,
    Quote2,
    Short,
    Long,
    LongQuote1,
    LongQuote2
  };

  void step(char c) {
    // A byte counts for the position before any state decides about it.
    if (c == '\n') {
      ++line_;
      column_ = 0;
    } else if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) {
      ++column_;  // columns count characters, not UTF-8 continuation bytes
    }
    switch (state_) {
      case State::Code:
        code(c);
        return;
      case State::Escape:  // the byte after a backslash: data, whatever it is
        state_ = escapeFrom_;
        return;
      case State::Comment:
        if (c == '\n' || c == '\r') state_ = State::Code;
        return;
      case State::Iri:
        if (c == '>') {
          state_ = State::Code;
        } else if (static_cast<unsigned char>(c) <= 0x20 || c == '<' || c == '"' || c == '{' ||
                   c == '}' || c == '|' || c == '^' || c == '`') {
          // Not an IRI character: serd stops here, so count from here on.
          state_ = State::Code;
          code(c);
        }
        return;
      case State::Quote1:  // one quote: a short string, or the start of "" or """
        if (c == quote_) {
          state_ = State::Quote2;
        } else {
          state_ = State::Short;
          inString(c, State::Short);
        }
        return;
      case State::Quote2:  // two quotes: a long string, or an empty short one
        if (c == quote_) {
          state_ = State::Long;
        } else {
          state_ = State::Code;
          code(c);
        }
        return;
      case State::Short:
        inString(c, State::Short);
        return;
      case State::Long:
        inString(c, State::Long);
        return;
      case State::LongQuote1:
        if (c == quote_) {
          state_ = State::LongQuote2;
        } else {
          if (c == '\\' && out_ && !out_->empty()) out_->insert(out_->size() - 1, 1, '\\');
          state_ = State::Long;
          inString(c, State::Long);
        }
        return;
      case State::LongQuote2:
        if (c == quote_) {
          state_ = State::Code;
        } else {
          state_ = State::Long;
          inString(c, State::Long);
        }
        return;
    }
  }

  void code(char c) {
    switch (c) {
      case '#':
        state_ = State::Comment;
        return;
      case '<':
        state_ = State::Iri;
        return;
      case '"':
      case '\'':
        quote_ = c;
        state_ = State::Quote1;
        return;
      case '\\':  // an escaped character in a local name (ex:a\( or ex:a\')
        escapeFrom_ = State::Code;
        state_ = State::Escape;
        return;
      case '[':
      case '(':
      case '{':
        if (++depth_ > max_) failed_ = true;
        return;
      case ']':
      case ')':
      case '}':
        if (depth_ > 0) --depth_;
        return;
      default:
        return;
    }
  }

  // Inside a string's text (`in`: Short or Long).
  void inString(char c, State in) {
    if (c == '\\') {
      escapeFrom_ = in;
      state_ = State::Escape;
    } else if (c == quote_) {
      state_ = in == State::Short ? State::Code : State::LongQuote1;
    } else if (in == State::Short && (c == '\n' || c == '\r')) {
      state_ = State::Code;  // a short string cannot hold a line break: serd stops here
    }
  }

  const unsigned max_;
  std::string* out_ = nullptr;
  unsigned depth_ = 0;
  unsigned line_ = 1, column_ = 0;
  bool failed_ = false;
  State state_ = State::Code, escapeFrom_ = State::Code;
  char quote_ = '"';
};

/// The syntaxes that nest (and so are scanned first).
bool nests(RdfSyntax s) { return s == RdfSyntax::Turtle || s == RdfSyntax::TriG; }

/// A byte source over a FILE* that scans (and repairs, see NestingScanner) what it hands
/// serd: past the nesting limit it reports the end of the input, before serd sees the bracket.
struct ScanningFileSource {
  std::FILE* file;
  NestingScanner scanner;
  std::string pending;  // scanned, not yet handed to serd
  std::size_t at = 0;
  bool eof = false;
  static size_t read(void* buf, size_t size, size_t nmemb, void* stream) {
    auto* s = static_cast<ScanningFileSource*>(stream);
    const size_t want = size * nmemb;
    if (want == 0) return 0;
    char chunk[4096];
    // Only what is decided goes out: the last byte waits while a rewrite of it may come. And
    // serd takes a short read for the end of the input, so a read is short only at the end.
    auto ready = [&] {
      const size_t left = s->pending.size() - s->at;
      return left - (left > 0 && s->scanner.undecided() ? 1 : 0);
    };
    while (!s->eof && ready() < want) {
      const size_t n = std::fread(chunk, 1, sizeof chunk, s->file);
      if (n == 0) {
        s->eof = true;
        break;
      }
      if (s->at > 0) {
        s->pending.erase(0, s->at);
        s->at = 0;
      }
      if (!s->scanner.feed(chunk, n, &s->pending)) return 0;
    }
    const size_t left = s->pending.size() - s->at;
    const size_t n = std::min(want, s->eof ? left : ready()) / size * size;
    std::memcpy(buf, s->pending.data() + s->at, n);
    s->at += n;
    return n / size;
  }
  static int error(void* stream) {
    auto* s = static_cast<ScanningFileSource*>(stream);
    return s->scanner.failed() || std::ferror(s->file) ? 1 : 0;
  }
};

/// Per-document parse state shared with serd's C callbacks.
struct ParseState {
  const ParseOptions* options = nullptr;
  const StatementSink* sink = nullptr;
  SerdEnv* env = nullptr;
  std::string base;  // current base IRI, resolved
  std::uint64_t count = 0;
  std::optional<SyntaxError> error;
  std::string callbackError;     // a problem found in a callback
  std::exception_ptr sinkError;  // an exception thrown by the sink, re-thrown after serd returns
  // Scratch buffers that own expanded IRIs for the duration of one statement.
  std::string bufs[5];
};

/// Expands a CURIE or resolves a relative IRI into `buf`; returns false when impossible.
bool expandIri(ParseState& st, const SerdNode* n, std::string& buf, std::string_view& out) {
  std::string_view v = view(n);
  if (n->type == SERD_URI) {
    if (st.options->syntax == RdfSyntax::NTriples || st.options->syntax == RdfSyntax::NQuads ||
        hasIriScheme(v)) {
      out = v;
      return true;
    }
    if (st.base.empty()) return false;
    buf = resolveIri(st.base, v);
    out = buf;
    return true;
  }
  SerdChunk prefix{}, suffix{};
  if (serd_env_expand(st.env, n, &prefix, &suffix) != SERD_SUCCESS) return false;
  buf.assign(reinterpret_cast<const char*>(prefix.buf), prefix.len);
  buf.append(reinterpret_cast<const char*>(suffix.buf), suffix.len);
  out = buf;
  return true;
}

bool toView(ParseState& st, const SerdNode* n, std::string& buf, TermView& out) {
  switch (n->type) {
    case SERD_URI:
    case SERD_CURIE:
      out.kind = TermKind::Iri;
      return expandIri(st, n, buf, out.value);
    case SERD_BLANK:
      out.kind = TermKind::Blank;
      out.value = view(n);
      return true;
    case SERD_LITERAL:
      out.kind = TermKind::Literal;
      out.value = view(n);
      return true;
    default:
      return false;
  }
}

SerdStatus onBase(void* handle, const SerdNode* uri) {
  auto* st = static_cast<ParseState*>(handle);
  std::string_view v = view(uri);
  if (hasIriScheme(v)) {
    st->base.assign(v);
  } else if (!st->base.empty()) {
    st->base = resolveIri(st->base, v);
  } else {
    st->callbackError = "relative base IRI without an enclosing base";
    return SERD_ERR_BAD_ARG;
  }
  return SERD_SUCCESS;
}

SerdStatus onPrefix(void* handle, const SerdNode* name, const SerdNode* uri) {
  auto* st = static_cast<ParseState*>(handle);
  std::string_view v = view(uri);
  if (hasIriScheme(v)) return serd_env_set_prefix(st->env, name, uri);
  if (st->base.empty()) {
    st->callbackError = "relative prefix IRI without a base";
    return SERD_ERR_BAD_ARG;
  }
  std::string resolved = resolveIri(st->base, v);
  SerdNode r = serd_node_from_string(SERD_URI, reinterpret_cast<const uint8_t*>(resolved.c_str()));
  return serd_env_set_prefix(st->env, name, &r);
}

SerdStatus onStatement(void* handle, SerdStatementFlags, const SerdNode* graph,
                       const SerdNode* subject, const SerdNode* predicate, const SerdNode* object,
                       const SerdNode* datatype, const SerdNode* lang) {
  auto* st = static_cast<ParseState*>(handle);
  TermView s, p, o, g;
  if (!toView(*st, subject, st->bufs[0], s) || !toView(*st, predicate, st->bufs[1], p) ||
      !toView(*st, object, st->bufs[2], o) ||
      (graph && graph->buf && !toView(*st, graph, st->bufs[3], g))) {
    st->callbackError = "cannot resolve an IRI (undefined prefix or relative IRI without base)";
    return SERD_ERR_BAD_CURIE;
  }
  if (o.kind == TermKind::Literal) {
    if (lang && lang->buf) {
      o.lang = view(lang);
      o.datatype = vocab::kRdfLangString;
    } else if (datatype && datatype->buf) {
      if (!expandIri(*st, datatype, st->bufs[4], o.datatype)) {
        st->callbackError = "cannot resolve a datatype IRI";
        return SERD_ERR_BAD_CURIE;
      }
    } else {
      o.datatype = vocab::kXsdString;
    }
  }
  for (const TermView* t : {&s, &p, &o, &g}) {
    if (!isValidUtf8(t->value)) {
      st->callbackError = "invalid Unicode (a surrogate or malformed UTF-8) in a term";
      return SERD_ERR_BAD_SYNTAX;
    }
  }
  try {
    (*st->sink)(s, p, o, g);
  } catch (...) {
    st->sinkError = std::current_exception();
    return SERD_ERR_UNKNOWN;
  }
  ++st->count;
  return SERD_SUCCESS;
}

SerdStatus onError(void* handle, const SerdError* error) {
  auto* st = static_cast<ParseState*>(handle);
  if (st->error) return SERD_SUCCESS;
  char msg[512];
  va_list args;
  va_copy(args, *error->args);
  std::vsnprintf(msg, sizeof msg, error->fmt, args);
  va_end(args);
  std::string m(msg);
  while (!m.empty() && (m.back() == '\n' || m.back() == ' ')) m.pop_back();
  st->error.emplace(m, error->line, error->col);
  return SERD_SUCCESS;
}

struct ReaderDeleter {
  void operator()(SerdReader* r) const { serd_reader_free(r); }
};
struct EnvDeleter {
  void operator()(SerdEnv* e) const { serd_env_free(e); }
};

using ReaderPtr = std::unique_ptr<SerdReader, ReaderDeleter>;

/// A byte source over a memory block, with fread's contract (NUL bytes are data).
struct MemorySource {
  const char* data;
  size_t left;
  static size_t read(void* buf, size_t size, size_t nmemb, void* stream) {
    auto* m = static_cast<MemorySource*>(stream);
    size_t n = std::min(size * nmemb, m->left);
    std::memcpy(buf, m->data, n);
    m->data += n;
    m->left -= n;
    return size ? n / size : 0;
  }
  static int error(void*) { return 0; }
};

ReaderPtr makeReader(ParseState& st) {
  const ParseOptions& options = *st.options;
  ReaderPtr reader(serd_reader_new(toSerd(options.syntax), &st, nullptr, onBase, onPrefix,
                                   onStatement, nullptr));
  serd_reader_set_strict(reader.get(), true);
  serd_reader_set_error_sink(reader.get(), onError, &st);
  if (!options.blankPrefix.empty())
    serd_reader_add_blank_prefix(reader.get(),
                                 reinterpret_cast<const uint8_t*>(options.blankPrefix.c_str()));
  return reader;
}

void throwIfFailed(ParseState& st, SerdStatus status) {
  if (st.sinkError) std::rethrow_exception(st.sinkError);
  if (st.error) throw *st.error;
  if (!st.callbackError.empty()) throw SyntaxError(st.callbackError, 0, 0);
  if (status != SERD_SUCCESS && status != SERD_FAILURE)
    throw SyntaxError(reinterpret_cast<const char*>(serd_strerror(status)), 0, 0);
}

/// Runs `read(state)` with a fresh parse state; `read` makes its own reader(s).
template <typename ReadFn>
std::uint64_t parseWith(const ParseOptions& options, const StatementSink& sink, ReadFn&& read) {
  ParseState st;
  st.options = &options;
  st.sink = &sink;
  std::unique_ptr<SerdEnv, EnvDeleter> env(serd_env_new(nullptr));
  st.env = env.get();
  st.base = options.baseIri;
  throwIfFailed(st, read(st));
  return st.count;
}

}  // namespace

std::optional<RdfSyntax> syntaxFromExtension(std::string_view path) {
  std::string buf;
  std::string_view p = lower(path, buf);
  if (endsWith(p, ".gz")) p = p.substr(0, p.size() - 3);
  if (endsWith(p, ".nt")) return RdfSyntax::NTriples;
  if (endsWith(p, ".nq")) return RdfSyntax::NQuads;
  if (endsWith(p, ".ttl")) return RdfSyntax::Turtle;
  if (endsWith(p, ".trig")) return RdfSyntax::TriG;
  return std::nullopt;
}

std::optional<RdfSyntax> syntaxFromName(std::string_view name) {
  std::string buf;
  std::string_view n = lower(name, buf);
  if (n == "nt" || n == "ntriples" || n == "n-triples") return RdfSyntax::NTriples;
  if (n == "nq" || n == "nquads" || n == "n-quads") return RdfSyntax::NQuads;
  if (n == "ttl" || n == "turtle") return RdfSyntax::Turtle;
  if (n == "trig") return RdfSyntax::TriG;
  return std::nullopt;
}

std::optional<RdfSyntax> syntaxFromMediaType(std::string_view mediaType) {
  std::string buf;
  std::string_view m = lower(mediaType, buf);
  if (auto semi = m.find(';'); semi != std::string_view::npos) m = m.substr(0, semi);
  while (!m.empty() && m.back() == ' ') m.remove_suffix(1);
  while (!m.empty() && m.front() == ' ') m.remove_prefix(1);
  if (m == "application/n-triples" || m == "text/plain") return RdfSyntax::NTriples;
  if (m == "application/n-quads") return RdfSyntax::NQuads;
  if (m == "text/turtle" || m == "application/x-turtle") return RdfSyntax::Turtle;
  if (m == "application/trig" || m == "application/x-trig") return RdfSyntax::TriG;
  return std::nullopt;
}

std::string_view mediaType(RdfSyntax syntax) {
  switch (syntax) {
    case RdfSyntax::NTriples:
      return "application/n-triples";
    case RdfSyntax::NQuads:
      return "application/n-quads";
    case RdfSyntax::Turtle:
      return "text/turtle";
    case RdfSyntax::TriG:
      return "application/trig";
  }
  return "text/turtle";
}

std::uint64_t parseFile(const std::string& path, const ParseOptions& options,
                        const StatementSink& sink) {
  std::FILE* f = path == "-" ? stdin : std::fopen(path.c_str(), "rb");
  if (!f) throw SyntaxError("cannot open " + path + ": " + std::strerror(errno), 0, 0);
  struct Closer {
    std::FILE* f;
    ~Closer() {
      if (f != stdin) std::fclose(f);
    }
  } closer{f};
  return parseStream(f, path, options, sink);
}

std::uint64_t parseStream(std::FILE* file, const std::string& name, const ParseOptions& options,
                          const StatementSink& sink) {
  if (options.syntax == RdfSyntax::NTriples || options.syntax == RdfSyntax::NQuads) {
    // Line formats are fed in blocks of whole lines, each to a fresh reader: serd 0.30's
    // N-Quads reader keeps a little memory per statement until the reader is freed, and
    // blocks keep memory flat. Error lines are offset by the lines of earlier blocks.
    return parseWith(options, sink, [&](ParseState& st) {
      unsigned lineOffset = 0;
      std::string block, carry;
      std::vector<char> page(size_t{1} << 22);
      for (;;) {
        size_t n = std::fread(page.data(), 1, page.size(), file);
        if (n == 0 && std::ferror(file))
          throw SyntaxError("cannot read " + name + ": " + std::strerror(errno), 0, 0);
        block.assign(carry);
        block.append(page.data(), n);
        carry.clear();
        if (n > 0) {
          auto last = block.rfind('\n');
          if (last == std::string::npos) {
            carry.swap(block);
            continue;
          }
          carry.assign(block, last + 1, std::string::npos);
          block.resize(last + 1);
        }
        ReaderPtr reader = makeReader(st);
        MemorySource src{block.data(), block.size()};
        SerdStatus status =
            serd_reader_read_source(reader.get(), MemorySource::read, MemorySource::error, &src,
                                    reinterpret_cast<const uint8_t*>(name.c_str()), 4096);
        if (st.error) st.error->line += lineOffset;
        if (st.error || st.sinkError || !st.callbackError.empty() ||
            (status != SERD_SUCCESS && status != SERD_FAILURE))
          return status;
        lineOffset += static_cast<unsigned>(std::count(block.begin(), block.end(), '\n'));
        if (n == 0) return SERD_SUCCESS;
      }
    });
  }
  return parseWith(options, sink, [&](ParseState& st) {
    ReaderPtr reader = makeReader(st);
    ScanningFileSource src{file, NestingScanner(options.maxNestingDepth), {}, 0, false};
    const SerdStatus status =
        serd_reader_read_source(reader.get(), ScanningFileSource::read, ScanningFileSource::error,
                                &src, reinterpret_cast<const uint8_t*>(name.c_str()), 4096);
    // Before serd's own complaint about the input cut short.
    if (src.scanner.failed()) throw src.scanner.error();
    return status;
  });
}

std::uint64_t parseString(std::string_view text, const ParseOptions& options,
                          const StatementSink& sink) {
  // serd reads a string up to its first NUL: a NUL inside would cut the document short
  // silently, and an empty string makes it read past its end (serd 0.30.16).
  if (const auto nul = text.find('\0'); nul != std::string_view::npos) {
    const std::string_view before = text.substr(0, nul);
    const auto line = static_cast<unsigned>(std::count(before.begin(), before.end(), '\n')) + 1;
    const auto lineStart = before.rfind('\n');
    const auto column =
        static_cast<unsigned>(lineStart == std::string_view::npos ? nul + 1 : nul - lineStart);
    throw SyntaxError("a NUL byte (not allowed in RDF text; write \\u0000 in a string)", line,
                      column);
  }
  if (text.empty()) return 0;
  std::string copy;  // serd needs a NUL-terminated buffer
  if (nests(options.syntax)) {
    copy.reserve(text.size() + 16);
    NestingScanner scanner(options.maxNestingDepth);
    if (!scanner.feed(text.data(), text.size(), &copy)) throw scanner.error();
  } else {
    copy.assign(text);
  }
  return parseWith(options, sink, [&](ParseState& st) {
    ReaderPtr reader = makeReader(st);
    return serd_reader_read_string(reader.get(), reinterpret_cast<const uint8_t*>(copy.c_str()));
  });
}

}  // namespace rkg::storage
