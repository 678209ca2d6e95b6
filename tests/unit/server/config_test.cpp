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

TEST(Config, PageSizeIsAPowerOfTwoInSQLitesRange) {
  EXPECT_EQ(ServerConfig{}.pageSize, 1024);
  EXPECT_EQ(parseCommandLine({"--page-size", "4096"}).config.pageSize, 4096);
  EXPECT_EQ(parseCommandLine({"--page-size", "512"}).config.pageSize, 512);
  EXPECT_THROW(parseCommandLine({"--page-size", "3000"}), ConfigError);
  EXPECT_THROW(parseCommandLine({"--page-size", "256"}), ConfigError);
  EXPECT_THROW(parseCommandLine({"--page-size", "131072"}), ConfigError);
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
  EXPECT_EQ(c.scene, "marker_pen.json");
  EXPECT_EQ(c.specifyMethod, "combined");
}

TEST(Config, RobotAndKnowledgeBaseOptionsAreKeysAndFlags) {
  ServerConfig defaults;
  EXPECT_EQ(defaults.scene, "marker_pen.json");
  EXPECT_DOUBLE_EQ(defaults.simSpeed, 1);
  EXPECT_FALSE(defaults.noRobot || defaults.noKb || defaults.loadKb || defaults.noOntology);
  EXPECT_EQ(defaults.specifyMethod, "combined");

  ServerConfig c;
  applyConfigText(
      "scene = lemon_bowl.json\nscenes-dir = /srv/scenes\nsim-speed = 10\nno-robot = yes\n"
      "kb = /srv/kb\nload-kb = true\nno-kb = off\nspecify-method = image\n"
      "ontology-dir = /srv/onto\nno-ontology = 1\n",
      c, "robot.conf");
  EXPECT_EQ(c.scene, "lemon_bowl.json");
  EXPECT_EQ(c.scenesDir, "/srv/scenes");
  EXPECT_DOUBLE_EQ(c.simSpeed, 10);
  EXPECT_TRUE(c.noRobot);
  EXPECT_EQ(c.kbDir, "/srv/kb");
  EXPECT_TRUE(c.loadKb);
  EXPECT_FALSE(c.noKb);
  EXPECT_EQ(c.specifyMethod, "image");
  EXPECT_EQ(c.ontologyDir, "/srv/onto");
  EXPECT_TRUE(c.noOntology);

  // The same names as flags (booleans bare), overriding the file.
  std::string file = tempFile("robot.conf", "sim-speed = 10\nspecify-method = image\n");
  auto cl =
      parseCommandLine({"--config", file, "--sim-speed", "0", "--no-kb", "--load-kb", "--no-robot",
                        "--no-ontology", "--scene=pen_box.json", "--scenes-dir", "/s", "--kb", "/k",
                        "--ontology-dir", "/o", "--specify-method", "symbolic"});
  EXPECT_DOUBLE_EQ(cl.config.simSpeed, 0);
  EXPECT_TRUE(cl.config.noKb);
  EXPECT_TRUE(cl.config.loadKb);
  EXPECT_TRUE(cl.config.noRobot);
  EXPECT_TRUE(cl.config.noOntology);
  EXPECT_EQ(cl.config.scene, "pen_box.json");
  EXPECT_EQ(cl.config.scenesDir, "/s");
  EXPECT_EQ(cl.config.kbDir, "/k");
  EXPECT_EQ(cl.config.ontologyDir, "/o");
  EXPECT_EQ(cl.config.specifyMethod, "symbolic");
  std::filesystem::remove(file);

  EXPECT_THROW(applyConfigText("sim-speed = -1\n", c, "f"), ConfigError);
  EXPECT_THROW(applyConfigText("sim-speed = fast\n", c, "f"), ConfigError);
  EXPECT_THROW(applyConfigText("sim-speed = 2x\n", c, "f"), ConfigError);
  EXPECT_THROW(applyConfigText("specify-method = guess\n", c, "f"), ConfigError);
  EXPECT_THROW(applyConfigText("realtime-priority = 100\n", c, "f"), ConfigError);
  EXPECT_THROW(applyConfigText("realtime-priority = high\n", c, "f"), ConfigError);
  EXPECT_THROW(applyConfigText("no-kb = perhaps\n", c, "f"), ConfigError);
  EXPECT_THROW(parseCommandLine({"--scene"}), ConfigError);
}

TEST(Config, ConnectionLimitsAreKeysAndFlags) {
  ServerConfig d;
  EXPECT_EQ(d.keepAliveTimeoutMs, 5000);
  EXPECT_EQ(d.maxConnectionsPerClient, 256);
  ServerConfig c =
      parseCommandLine({"--keep-alive-timeout-ms", "300", "--header-timeout-ms", "400",
                        "--read-timeout-ms", "500", "--body-timeout-ms", "600",
                        "--max-header-bytes", "8192", "--max-connections-per-client", "0"})
          .config;
  EXPECT_EQ(c.keepAliveTimeoutMs, 300);
  EXPECT_EQ(c.headerTimeoutMs, 400);
  EXPECT_EQ(c.readTimeoutMs, 500);
  EXPECT_EQ(c.bodyTimeoutMs, 600);
  EXPECT_EQ(c.maxHeaderBytes, 8192u);
  EXPECT_EQ(c.maxConnectionsPerClient, 0);
  EXPECT_THROW(parseCommandLine({"--header-timeout-ms", "0"}), ConfigError);
  EXPECT_THROW(parseCommandLine({"--max-header-bytes", "10"}), ConfigError);
}

TEST(Config, RecursionLimitsAreKeysAndFlags) {
  ServerConfig d;
  EXPECT_EQ(d.maxQueryDepth, 400u);
  EXPECT_EQ(d.maxTreeDepth, 64u);
  EXPECT_EQ(d.maxTreeNodes, 10000u);
  ServerConfig c;
  applyConfigText("max-query-depth = 50\nmax-tree-depth = 8\nmax-tree-nodes = 100\n", c, "f");
  EXPECT_EQ(c.maxQueryDepth, 50u);
  EXPECT_EQ(c.maxTreeDepth, 8u);
  EXPECT_EQ(c.maxTreeNodes, 100u);
  c = parseCommandLine({"--max-query-depth", "1000", "--max-tree-nodes", "20"}).config;
  EXPECT_EQ(c.maxQueryDepth, 1000u);
  EXPECT_EQ(c.maxTreeNodes, 20u);
  EXPECT_THROW(parseCommandLine({"--max-query-depth", "0"}), ConfigError);
  EXPECT_THROW(parseCommandLine({"--max-tree-depth", "0"}), ConfigError);
  EXPECT_THROW(parseCommandLine({"--max-tree-nodes", "-1"}), ConfigError);
  EXPECT_EQ(parseCommandLine({"--query-nice", "0"}).config.queryNice, 0);
  EXPECT_EQ(d.retention, "forever");
  EXPECT_EQ(parseCommandLine({"--retention", "days:30"}).config.retention, "days:30");
  ServerConfig r;
  applyConfigText("retention = tasks:100\nprune-interval-s = 60\nbackup-dir = /b\n", r, "f");
  EXPECT_EQ(r.retention, "tasks:100");
  EXPECT_EQ(r.pruneIntervalSeconds, 60u);
  EXPECT_EQ(r.backupDir, "/b");
  EXPECT_THROW(parseCommandLine({"--retention", "30"}), ConfigError);
  EXPECT_THROW(parseCommandLine({"--retention", "days:"}), ConfigError);
  EXPECT_THROW(parseCommandLine({"--query-nice", "20"}), ConfigError);
}

TEST(Config, UsageListsEveryKeyAsAFlag) {
  const std::string text = usage();
  for (const char* flag : {"--db",
                           "--bind",
                           "--port",
                           "--token-file",
                           "--read-only",
                           "--union-default-graph",
                           "--max-body-bytes",
                           "--query-timeout-ms",
                           "--max-result-rows",
                           "--max-concurrent-queries",
                           "--retry-after",
                           "--threads",
                           "--keep-alive-requests",
                           "--keep-alive-timeout-ms",
                           "--header-timeout-ms",
                           "--read-timeout-ms",
                           "--body-timeout-ms",
                           "--max-header-bytes",
                           "--max-connections-per-client",
                           "--cors-origin",
                           "--load-dir",
                           "--max-query-depth",
                           "--query-nice",
                           "--retention",
                           "--prune-interval-s",
                           "--backup-dir",
                           "--max-tree-depth",
                           "--max-tree-nodes",
                           "--group-commit-batch",
                           "--synchronous-full",
                           "--realtime-priority",
                           "--group-commit-gather-us",
                           "--cheap-query-us",
                           "--log-level",
                           "--scene",
                           "--scenes-dir",
                           "--sim-speed",
                           "--no-robot",
                           "--kb",
                           "--load-kb",
                           "--no-kb",
                           "--specify-method",
                           "--ontology-dir",
                           "--no-ontology"}) {
    EXPECT_NE(text.find(std::string("  ") + flag + " "), std::string::npos) << flag;
    // ... and each is a key the config format accepts.
    ServerConfig c;
    const std::string key = std::string(flag).substr(2);
    EXPECT_NO_THROW({
      try {
        applyOption(key, "1", c);
      } catch (const ConfigError& e) {
        // A value of the wrong kind is fine here; an unknown key is not.
        if (std::string(e.what()).find("unknown option") != std::string::npos) throw;
      }
    }) << key;
  }
}
