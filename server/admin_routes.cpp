// SPDX-License-Identifier: MIT
// POST /admin/backup, POST /admin/prune and the periodic pruner.
#include "server/admin_routes.h"

#include <pthread.h>

#include <ctime>
#include <filesystem>
#include <stdexcept>

#include "server/log.h"
#include "server/protocol.h"
#include "storage/backup.h"
#include "storage/error.h"

namespace rkg::server {
namespace {

std::string param(const HttpRequest& r, std::string_view name) {
  for (const auto& [k, v] : parseForm(r.query))
    if (k == name) return v;
  return {};
}

bool plainFileName(const std::string& n) {
  if (n.empty() || n.size() > 200 || n.front() == '.') return false;
  for (unsigned char c : n)
    if (!(std::isalnum(c) || c == '.' || c == '-' || c == '_')) return false;
  return true;
}

std::string utcStamp() {
  std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%dT%H%M%SZ", &tm);
  return buf;
}

}  // namespace

AdminRoutes::AdminRoutes(const ServerConfig& config, storage::QuadStore& store,
                         storage::WriterQueue& writer, Endpoint& endpoint)
    : config_(config), store_(store), writer_(writer), endpoint_(endpoint) {}

AdminRoutes::~AdminRoutes() {
  {
    std::lock_guard lock(mu_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (pruner_.joinable()) pruner_.join();
}

Reply AdminRoutes::backup(const HttpRequest& request) {
  endpoint_.authorizeWrite(request);
  std::string name = param(request, "name");
  if (name.empty()) name = "rkg-" + utcStamp() + ".db";
  if (!plainFileName(name))
    throw ProtocolError(400, "name: '" + name.substr(0, 80) +
                                 "' is not a plain file name (letters, digits, . - _)");
  const std::filesystem::path dir =
      config_.backupDir.empty() ? std::filesystem::absolute(config_.db).parent_path() / "backups"
                                : std::filesystem::path(config_.backupDir);
  std::filesystem::create_directories(dir);
  const std::string file = (dir / name).string();
  if (std::filesystem::exists(file)) throw ProtocolError(409, "backup " + file + " exists");
  const auto r = storage::backup(store_, file);
  log(LogLevel::Info, "backup " + file + ": data version " + std::to_string(r.dataVersion) + ", " +
                          std::to_string(r.bytes) + " bytes");
  char buf[160];
  std::snprintf(buf, sizeof buf, ",\"dataVersion\":%llu,\"bytes\":%llu,\"seconds\":%.3f}",
                static_cast<unsigned long long>(r.dataVersion),
                static_cast<unsigned long long>(r.bytes), r.seconds);
  std::string quoted;
  for (char c : file) {
    if (c == '"' || c == '\\') quoted += '\\';
    quoted += c;
  }
  return jsonReply(200, "{\"file\":\"" + quoted + "\"" + buf);
}

PruneReport AdminRoutes::pruneNow(const RetentionPolicy& policy, bool dryRun) {
  std::lock_guard lock(pruneMu_);
  PruneOptions po;
  po.dryRun = dryRun;
  return rkg::server::prune(
      store_, [this](const std::function<void(storage::WriteTxn&)>& body) { writer_.run(body); },
      policy, po);
}

Reply AdminRoutes::prune(const HttpRequest& request) {
  endpoint_.authorizeWrite(request);
  RetentionPolicy policy;
  try {
    const std::string given = param(request, "retention");
    policy = RetentionPolicy::parse(given.empty() ? config_.retention : given);
  } catch (const std::invalid_argument& e) {
    throw ProtocolError(400, e.what());
  }
  const std::string dry = param(request, "dry-run");
  return jsonReply(200, pruneNow(policy, dry == "true" || dry == "1").toJson());
}

void AdminRoutes::startPeriodicPruning() {
  const RetentionPolicy policy = RetentionPolicy::parse(config_.retention);
  if (policy.kind == RetentionPolicy::Kind::Forever || config_.pruneIntervalSeconds == 0) return;
  pruner_ = std::thread([this, policy] {
    pthread_setname_np(pthread_self(), "rkg-prune");
    std::unique_lock lock(mu_);
    while (!cv_.wait_for(lock, std::chrono::seconds(config_.pruneIntervalSeconds),
                         [this] { return stopping_; })) {
      lock.unlock();
      try {
        const auto r = pruneNow(policy, false);
        if (!r.graphs.empty())
          log(LogLevel::Info, "prune (" + policy.toString() + "): " + r.toJson());
      } catch (const std::exception& e) {
        log(LogLevel::Warn, std::string("prune failed: ") + e.what());
      }
      lock.lock();
    }
  });
}

}  // namespace rkg::server
