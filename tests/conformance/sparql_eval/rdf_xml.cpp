// SPDX-License-Identifier: MIT
// RDF/XML through expat's namespace-aware parser: a stack of node and property frames.
#include "tests/conformance/sparql_eval/rdf_xml.h"

#include <expat.h>

#include <algorithm>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "storage/iri.h"

namespace rkg::conformance {
namespace {

using storage::Term;

constexpr std::string_view kRdfNs = "http://www.w3.org/1999/02/22-rdf-syntax-ns#";
constexpr std::string_view kXmlNs = "http://www.w3.org/XML/1998/namespace";

struct Frame {
  enum class Kind { Root, Node, Property } kind = Kind::Root;
  std::optional<Term> subject;    // Node: the node; Property: the subject it belongs to
  std::optional<Term> predicate;  // Property
  std::string datatype, lang, base, text;
  bool hasObject = false;
  int liCounter = 0;
};

class Reader {
 public:
  Reader(std::string base, const TripleSink& sink) : sink_(sink) {
    Frame root;
    root.base = std::move(base);
    stack_.push_back(root);
  }

  void start(const char* name, const char** attrs) {
    Frame parent = stack_.back();
    Frame f;
    f.base = parent.base;
    f.lang = parent.lang;
    std::vector<std::pair<std::string, std::string>> plain;
    std::optional<std::string> about, id, nodeId, resource, datatype, parseType;
    for (int i = 0; attrs[i]; i += 2) {
      std::string an = attrs[i], av = attrs[i + 1];
      if (an == std::string(kXmlNs) + "lang")
        f.lang = av;
      else if (an == std::string(kXmlNs) + "base")
        f.base = storage::resolveIri(parent.base, av);
      else if (an == rdf("about"))
        about = av;
      else if (an == rdf("ID"))
        id = av;
      else if (an == rdf("nodeID"))
        nodeId = av;
      else if (an == rdf("resource"))
        resource = av;
      else if (an == rdf("datatype"))
        datatype = av;
      else if (an == rdf("parseType"))
        parseType = av;
      else if (an.rfind(std::string(kXmlNs), 0) != 0)
        plain.emplace_back(an, av);
    }
    const std::string elem = name;
    if (elem == rdf("RDF")) {
      f.kind = Frame::Kind::Root;
    } else if (parent.kind == Frame::Kind::Root || parent.kind == Frame::Kind::Property) {
      f.kind = Frame::Kind::Node;
      if (about)
        f.subject = Term::iri(storage::resolveIri(f.base, *about));
      else if (id)
        f.subject = Term::iri(storage::resolveIri(f.base, "#" + *id));
      else if (nodeId)
        f.subject = Term::blank("x" + *nodeId);
      else
        f.subject = fresh();
      if (elem != rdf("Description")) sink_(*f.subject, Term::iri(rdf("type")), Term::iri(elem));
      for (const auto& [p, v] : plain) emit(*f.subject, p, Term::literal(v, {}), f.lang);
      if (parent.kind == Frame::Kind::Property) {
        sink_(*parent.subject, *parent.predicate, *f.subject);
        stack_.back().hasObject = true;
      }
    } else {
      f.kind = Frame::Kind::Property;
      f.subject = parent.subject;
      std::string pred = elem;
      if (pred == rdf("li")) pred = rdf("_" + std::to_string(++stack_.back().liCounter));
      f.predicate = Term::iri(pred);
      if (datatype) f.datatype = storage::resolveIri(f.base, *datatype);
      if (resource || nodeId || (!plain.empty() && !datatype)) {
        Term o = resource ? Term::iri(storage::resolveIri(f.base, *resource))
                 : nodeId ? Term::blank("x" + *nodeId)
                          : fresh();
        sink_(*f.subject, *f.predicate, o);
        for (const auto& [p, v] : plain) emit(o, p, Term::literal(v, {}), f.lang);
        f.hasObject = true;
      } else if (parseType && *parseType == "Resource") {
        Term o = fresh();
        sink_(*f.subject, *f.predicate, o);
        f.hasObject = true;
        stack_.push_back(f);
        Frame node;
        node.kind = Frame::Kind::Node;
        node.subject = o;
        node.base = f.base;
        node.lang = f.lang;
        node.text = "\x01";  // marks the implicit node: its end closes the property too
        stack_.push_back(node);
        return;
      }
    }
    stack_.push_back(f);
  }

  void end() {
    Frame f = stack_.back();
    stack_.pop_back();
    if (f.kind == Frame::Kind::Property && !f.hasObject) {
      Term o = !f.datatype.empty() ? Term::literal(f.text, f.datatype)
               : !f.lang.empty()   ? Term::langLiteral(f.text, f.lang)
                                   : Term::literal(f.text, {});
      sink_(*f.subject, *f.predicate, o);
    }
    if (f.kind == Frame::Kind::Node && f.text == "\x01") stack_.pop_back();
  }

  void text(const char* s, int len) {
    if (stack_.back().kind == Frame::Kind::Property)
      stack_.back().text.append(s, static_cast<std::size_t>(len));
  }

 private:
  static std::string rdf(std::string_view local) {
    return std::string(kRdfNs) + std::string(local);
  }
  Term fresh() { return Term::blank("rx" + std::to_string(++blank_)); }
  void emit(const Term& s, const std::string& p, Term o, const std::string& lang) {
    if (!lang.empty()) o = Term::langLiteral(o.value, lang);
    sink_(s, Term::iri(p), o);
  }
  const TripleSink& sink_;
  std::vector<Frame> stack_;
  int blank_ = 0;
};

}  // namespace

void parseRdfXmlFile(const std::string& path, const std::string& baseIri, const TripleSink& sink) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string doc = ss.str();
  Reader reader(baseIri, sink);
  // Names arrive as namespace + local name (separator removed below).
  XML_Parser p = XML_ParserCreateNS(nullptr, '\x02');
  XML_SetUserData(p, &reader);
  XML_SetElementHandler(
      p,
      [](void* ud, const XML_Char* name, const XML_Char** attrs) {
        auto strip = [](const char* n) {
          std::string s = n;
          s.erase(std::remove(s.begin(), s.end(), '\x02'), s.end());
          return s;
        };
        std::vector<std::string> owned;
        for (int i = 0; attrs[i]; ++i) owned.push_back(i % 2 == 0 ? strip(attrs[i]) : attrs[i]);
        std::vector<const char*> ptrs;
        for (const auto& o : owned) ptrs.push_back(o.c_str());
        ptrs.push_back(nullptr);
        static_cast<Reader*>(ud)->start(strip(name).c_str(), ptrs.data());
      },
      [](void* ud, const XML_Char*) { static_cast<Reader*>(ud)->end(); });
  XML_SetCharacterDataHandler(
      p, [](void* ud, const XML_Char* s, int len) { static_cast<Reader*>(ud)->text(s, len); });
  bool ok = XML_Parse(p, doc.data(), static_cast<int>(doc.size()), 1) != XML_STATUS_ERROR;
  std::string err = ok ? "" : XML_ErrorString(XML_GetErrorCode(p));
  XML_ParserFree(p);
  if (!ok) throw std::runtime_error("RDF/XML " + path + ": " + err);
}

}  // namespace rkg::conformance
