// SPDX-License-Identifier: MIT
// Update parser tests: every operation, targets, SILENT, separators and the data-block rules.
#include <gtest/gtest.h>

#include "query/parse/parser.h"

using namespace rkg::query;
using namespace rkg::query::ast;
using parse::parseUpdate;

namespace {

TEST(UpdateParser, GraphManagementOperations) {
  Update u = parseUpdate(
      "BASE <http://ex/> LOAD SILENT <a> INTO GRAPH <g> ; CLEAR DEFAULT ; DROP SILENT NAMED ;"
      " CLEAR ALL ; DROP GRAPH <g> ; CREATE SILENT GRAPH <n> ; ADD <a> TO DEFAULT ;"
      " MOVE SILENT DEFAULT TO GRAPH <b> ; COPY GRAPH <a> TO <b>");
  ASSERT_EQ(u.operations.size(), 9u);
  const auto& load = std::get<Load>(u.operations[0].v);
  EXPECT_TRUE(load.silent);
  EXPECT_EQ(load.source, "http://ex/a");
  EXPECT_EQ(load.into, "http://ex/g");
  EXPECT_EQ(std::get<Clear>(u.operations[1].v).target.kind, GraphTarget::Kind::Default);
  EXPECT_EQ(std::get<Drop>(u.operations[2].v).target.kind, GraphTarget::Kind::Named);
  EXPECT_TRUE(std::get<Drop>(u.operations[2].v).silent);
  EXPECT_EQ(std::get<Clear>(u.operations[3].v).target.kind, GraphTarget::Kind::All);
  EXPECT_EQ(std::get<Drop>(u.operations[4].v).target.iri, "http://ex/g");
  EXPECT_EQ(std::get<Create>(u.operations[5].v).graph, "http://ex/n");
  const auto& add = std::get<Transfer>(u.operations[6].v);
  EXPECT_EQ(add.kind, Transfer::Kind::Add);
  EXPECT_EQ(add.from.kind, GraphTarget::Kind::Graph);
  EXPECT_EQ(add.to.kind, GraphTarget::Kind::Default);
  const auto& move = std::get<Transfer>(u.operations[7].v);
  EXPECT_EQ(move.kind, Transfer::Kind::Move);
  EXPECT_TRUE(move.silent);
  EXPECT_EQ(move.to.iri, "http://ex/b");
  EXPECT_EQ(std::get<Transfer>(u.operations[8].v).kind, Transfer::Kind::Copy);
}

TEST(UpdateParser, DataOperations) {
  Update u = parseUpdate(
      "PREFIX : <http://ex/> INSERT DATA { :a :b 1 . GRAPH :g { :c :d _:x } } ;"
      " DELETE DATA { GRAPH :g { :c :d 'x' } :e :f :g }");
  ASSERT_EQ(u.operations.size(), 2u);
  const auto& ins = std::get<InsertData>(u.operations[0].v);
  ASSERT_EQ(ins.quads.size(), 2u);
  EXPECT_FALSE(ins.quads[0].graph);
  EXPECT_EQ(ins.quads[1].graph, Node::iri("http://ex/g"));
  EXPECT_TRUE(ins.quads[1].o.isBlank());
  const auto& del = std::get<DeleteData>(u.operations[1].v);
  ASSERT_EQ(del.quads.size(), 2u);
  EXPECT_TRUE(del.quads[0].graph.has_value());
  EXPECT_FALSE(del.quads[1].graph.has_value());
}

TEST(UpdateParser, ModifyWithUsing) {
  Update u = parseUpdate(
      "WITH <http://g> DELETE { ?s ?p ?o } INSERT { GRAPH <http://h> { ?s ?p [] } }"
      " USING <http://u> USING NAMED <http://n> WHERE { ?s ?p ?o }");
  const auto& m = std::get<Modify>(u.operations.at(0).v);
  EXPECT_EQ(m.with, "http://g");
  EXPECT_TRUE(m.hasDelete);
  EXPECT_TRUE(m.hasInsert);
  EXPECT_EQ(m.deleteTemplate.size(), 1u);
  ASSERT_EQ(m.insertTemplate.size(), 1u);
  EXPECT_EQ(m.insertTemplate[0].graph, Node::iri("http://h"));
  ASSERT_EQ(m.usingClauses.size(), 2u);
  EXPECT_FALSE(m.usingClauses[0].named);
  EXPECT_TRUE(m.usingClauses[1].named);
  EXPECT_EQ(m.where.elements.size(), 1u);
  Update ins = parseUpdate("INSERT { ?s <p> 1 } WHERE { ?s ?q ?o }");
  EXPECT_FALSE(std::get<Modify>(ins.operations[0].v).hasDelete);
  Update dw = parseUpdate("DELETE WHERE { ?s ?p ?o . GRAPH ?g { ?s ?p ?o } }");
  EXPECT_EQ(std::get<DeleteWhere>(dw.operations[0].v).quads.size(), 2u);
}

TEST(UpdateParser, SeparatorsAndEmptyRequests) {
  EXPECT_EQ(parseUpdate("").operations.size(), 0u);
  EXPECT_EQ(parseUpdate("PREFIX : <http://ex/>").operations.size(), 0u);
  EXPECT_EQ(parseUpdate("CLEAR ALL ;").operations.size(), 1u);
  EXPECT_EQ(parseUpdate("CLEAR ALL ; PREFIX : <http://ex/> CLEAR GRAPH :g").operations.size(), 2u);
  EXPECT_THROW(parseUpdate("CLEAR ALL CLEAR ALL"), ParseError);
  EXPECT_THROW(parseUpdate("CLEAR ALL ;;"), ParseError);
  EXPECT_THROW(parseUpdate("; CLEAR ALL"), ParseError);
}

TEST(UpdateParser, DataBlockRules) {
  EXPECT_THROW(parseUpdate("INSERT DATA { ?s <p> <o> }"), ParseError);
  EXPECT_THROW(parseUpdate("INSERT DATA { GRAPH ?g { <s> <p> <o> } }"), ParseError);
  EXPECT_THROW(parseUpdate("DELETE DATA { _:b <p> <o> }"), ParseError);
  EXPECT_THROW(parseUpdate("DELETE DATA { <s> <p> [] }"), ParseError);
  EXPECT_THROW(parseUpdate("DELETE WHERE { <s> <p> ( 1 ) }"), ParseError);
  EXPECT_THROW(parseUpdate("DELETE { <s> <p> _:b } WHERE {}"), ParseError);
  EXPECT_THROW(parseUpdate("INSERT DATA { GRAPH <g> { GRAPH <h> { <s> <p> <o> } } }"), ParseError);
  EXPECT_THROW(parseUpdate("INSERT DATA { <s> <p> <o> FILTER(true) }"), ParseError);
  // a blank node label of INSERT DATA may not be reused by another operation ...
  EXPECT_THROW(parseUpdate("INSERT DATA { _:b <p> 1 } ; INSERT DATA { _:b <p> 2 }"), ParseError);
  // ... but within one operation, across GRAPH blocks, it may; and templates may reuse labels
  EXPECT_NO_THROW(parseUpdate("INSERT DATA { GRAPH <g> { _:b <p> 1 } GRAPH <h> { _:b <p> 2 } }"));
  EXPECT_NO_THROW(parseUpdate("INSERT { _:b <p> 1 } WHERE {} ; INSERT { _:b <p> 2 } WHERE {}"));
}

TEST(UpdateParser, ErrorsNameThePosition) {
  try {
    parseUpdate("CREATE GRAPH <g> ;\nLOAD ;");
    FAIL() << "no error";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line, 2u);
    EXPECT_EQ(e.column, 6u);
    EXPECT_NE(e.detail.find("expected an IRI"), std::string::npos);
  }
}

}  // namespace
