// SPDX-License-Identifier: MIT
// Config file format, flags overriding the file, bad values refused, token files.
#include "server/config.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace rkg::server;

namespace {
std::string tempFile(const std::string& name, const std::string& text) {
  auto p = std::filesystem::temp_directory_path() /
           ("rkg_server_test_" + std::to_string(::getpid()) + name);
  std::ofstream(p) << text;
  return p.string();
}
}  // namespace

TEST(Config, DefaultsAreLoopbackAndPort7878) {
  ServerConfig c;
  EXPECT_EQ(c.bind, "127.0.0.1");
  EXPECT_EQ(c.port, 7878);
  EXPECT_FALSE(c.readOnly);
  EXPECT_TRUE(c.corsOrigin.empty());
  EXPECT_TRUE(c.loadDir.empty());
}

TEST(Config, FileKeysCommentsAndQuotes) {
  ServerConfig c;
  applyConfigText(
      "# comment\n\ndb = /var/lib/rkg/rkg.db\nport=9000\nread-only = yes\n"
      "cors-origin = \"https://ui.example\"\nmax-concurrent-queries = 3\r\n",
      c, "test.conf");
  EXPECT_EQ(c.db, "/var/lib/rkg/rkg.db");
  EXPECT_EQ(c.port, 9000);
  EXPECT_TRUE(c.readOnly);
  EXPECT_EQ(c.corsOrigin, "https://ui.example");
  EXPECT_EQ(c.maxConcurrentQueries, 3);
}

TEST(Config, ErrorsNameTheLine) {
  ServerConfig c;
  try {
    applyConfigText("db = x\nport = seventy\n", c, "f.conf");
    FAIL() << "accepted a bad port";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("f.conf:2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(applyConfigText("no-such-key = 1\n", c, "f"), ConfigError);
  EXPECT_THROW(applyConfigText("just words\n", c, "f"), ConfigError);
  EXPECT_THROW(applyConfigText("port = 70000\n", c, "f"), ConfigError);
  EXPECT_THROW(applyConfigText("read-only = maybe\n", c, "f"), ConfigError);
}

TEST(Config, FlagsOverrideTheFileWhereverConfigAppears) {
  std::string file =
      tempFile("a.conf", "port = 9000\nbind = 0.0.0.0\nunion-default-graph = true\n");
  auto cl = parseCommandLine({"--port", "9100", "--config", file, "--read-only", "--db=/tmp/x.db"});
  EXPECT_EQ(cl.config.port, 9100);
  EXPECT_EQ(cl.config.bind, "0.0.0.0");
  EXPECT_TRUE(cl.config.unionDefaultGraph);
  EXPECT_TRUE(cl.config.readOnly);
  EXPECT_EQ(cl.config.db, "/tmp/x.db");
  std::filesystem::remove(file);
}

TEST(Config, CommandLineErrors) {
  EXPECT_THROW(parseCommandLine({"--port"}), ConfigError);
  EXPECT_THROW(parseCommandLine({"--bogus", "1"}), ConfigError);
  EXPECT_THROW(parseCommandLine({"stray"}), ConfigError);
  EXPECT_THROW(parseCommandLine({"--config", "/nonexistent/rkgd.conf"}), ConfigError);
  EXPECT_TRUE(parseCommandLine({"--help"}).help);
}

TEST(Config, TokenFile) {
  std::string file = tempFile("tokens", "# tokens\n  alpha  \n\nbeta\n");
  auto t = readTokenFile(file);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0], "alpha");
  EXPECT_EQ(t[1], "beta");
  std::string empty = tempFile("empty", "# none\n");
  EXPECT_THROW(readTokenFile(empty), ConfigError);
  std::filesystem::remove(file);
  std::filesystem::remove(empty);
}

TEST(Config, ExampleConfigFileParses) {
  ServerConfig c;
  applyConfigFile(RKG_SOURCE_DIR "/deploy/rkgd.conf.example", c);
  EXPECT_EQ(c.bind, "127.0.0.1");
}
