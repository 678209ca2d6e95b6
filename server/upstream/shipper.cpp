// SPDX-License-Identifier: MIT
// The shipper: outbox rows -> SPARQL updates -> the upstream, in commit order.
#include "server/upstream/shipper.h"

#include <httplib.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "server/log.h"
#include "server/metrics.h"

namespace rkg::server::upstream {

using storage::Outbox;
using storage::OutboxOp;
using storage::OutboxRow;

namespace {

std::int64_t nowMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

bool isSuccess(int status) { return status >= 200 && status < 300; }

}  // namespace

Post httpPost(const std::string& url, const std::string& token, std::chrono::milliseconds timeout) {
  // scheme://host[:port] and the path; httplib's Client takes the first part.
  const auto schemeEnd = url.find("://");
  if (schemeEnd == std::string::npos)
    throw std::invalid_argument("upstream URL without scheme: " + url);
  const auto pathStart = url.find('/', schemeEnd + 3);
  const std::string origin = url.substr(0, pathStart);
  const std::string path = pathStart == std::string::npos ? "/" : url.substr(pathStart);
  auto client = std::make_shared<httplib::Client>(origin);
  if (!client->is_valid()) throw std::invalid_argument("upstream URL not usable: " + url);
  client->set_connection_timeout(timeout);
  client->set_read_timeout(timeout);
  client->set_write_timeout(timeout);
  client->set_keep_alive(true);
  if (!token.empty()) client->set_bearer_token_auth(token);
  return [client, path](const std::string& update) {
    PostResult r;
    auto res = client->Post(path, update, "application/sparql-update");
    if (!res) {
      r.message = httplib::to_string(res.error());
      return r;
    }
    r.status = res->status;
    if (!isSuccess(r.status)) r.message = res->body.substr(0, 300);
    return r;
  };
}

Shipper::Shipper(storage::QuadStore& store, storage::WriterQueue& writer,
                 std::shared_ptr<Outbox> outbox, Post post, ShipperOptions options)
    : store_(store),
      writer_(writer),
      outbox_(std::move(outbox)),
      post_(std::move(post)),
      options_(std::move(options)),
      maxQuads_(std::max<std::size_t>(1, options_.maxRequestQuads)) {}

Shipper::~Shipper() { stop(); }

void Shipper::start() {
  std::lock_guard lock(mu_);
  if (thread_.joinable()) return;
  stop_ = false;
  thread_ = std::thread([this] { loop(); });
  pthread_setname_np(thread_.native_handle(), "rkg-upstream");
}

void Shipper::stop() {
  {
    std::lock_guard lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool Shipper::sleep(std::chrono::milliseconds d) {
  std::unique_lock lock(mu_);
  return !cv_.wait_for(lock, d, [this] { return stop_; });
}

ShipperStats Shipper::stats() const {
  std::lock_guard lock(mu_);
  return stats_;
}

double Shipper::lagSeconds() const {
  std::lock_guard lock(mu_);
  if (stats_.oldestPendingMicros == 0) return 0;
  return std::max<double>(0, static_cast<double>(nowMicros() - stats_.oldestPendingMicros) / 1e6);
}

std::string Shipper::alarm() const {
  const storage::OutboxCounts c = outbox_->approx();
  if (outbox_->overflowed()) return "outbox full: changed graphs are resynced whole";
  if (static_cast<double>(c.bytes()) >=
      options_.nearCap * static_cast<double>(outbox_->options().maxBytes))
    return "outbox near its cap";
  std::lock_guard lock(mu_);
  if (stats_.consecutiveFailures >= static_cast<std::uint64_t>(options_.failingAfter))
    return "upstream failing: " + stats_.lastError;
  return "ok";
}

std::string Shipper::healthJson() const {
  const ShipperStats s = stats();
  const storage::OutboxCounts c = outbox_->approx();
  const std::string a = alarm();
  return nlohmann::json{{"status", a == "ok" ? "ok" : "warn"},
                        {"alarm", a},
                        {"lagSeconds", lagSeconds()},
                        {"pendingRows", c.rows},
                        {"pendingQuads", c.quads},
                        {"outboxBytes", c.bytes()},
                        {"outboxMaxBytes", outbox_->options().maxBytes},
                        {"sentQuads", s.sentQuads},
                        {"failedRequests", s.failedRequests},
                        {"lastError", s.lastError}}
      .dump();
}

void Shipper::addMetrics(Metrics& m) {
  m.addGauge("rkg_upstream_lag_seconds",
             "Age of the oldest committed change not yet acknowledged by the upstream.",
             [this] { return lagSeconds(); });
  m.addGauge("rkg_outbox_pending_quads", "Quads added or removed, waiting in the outbox.",
             [this] { return static_cast<double>(outbox_->approx().quads); });
  m.addGauge("rkg_outbox_pending_rows", "Outbox rows waiting (quads, graph clears, resyncs).",
             [this] { return static_cast<double>(outbox_->approx().rows); });
  m.addGauge("rkg_outbox_bytes", "Estimated bytes of the outbox's rows.",
             [this] { return static_cast<double>(outbox_->approx().bytes()); });
  m.addGauge("rkg_outbox_max_bytes", "The outbox's cap (upstream-outbox-max-bytes).",
             [this] { return static_cast<double>(outbox_->options().maxBytes); });
  m.addGauge("rkg_outbox_alarm",
             "1 when the outbox is near its cap or full, or the upstream fails.",
             [this] { return alarm() == "ok" ? 0.0 : 1.0; });
  m.addCounter("rkg_upstream_sent_quads_total", "Quads the upstream acknowledged.",
               [this] { return static_cast<double>(stats().sentQuads); });
  m.addCounter("rkg_upstream_sent_requests_total", "Update requests the upstream acknowledged.",
               [this] { return static_cast<double>(stats().sentRequests); });
  m.addCounter("rkg_upstream_failed_requests_total",
               "Update requests that failed (no answer or not 2xx) and were retried.",
               [this] { return static_cast<double>(stats().failedRequests); });
  m.addCounter("rkg_upstream_resyncs_total", "Graphs replaced whole after the outbox was full.",
               [this] { return static_cast<double>(stats().resyncs); });
}

bool Shipper::send(const std::string& text, std::size_t quads, bool* tooLarge) {
  std::chrono::milliseconds wait = options_.backoffMin;
  for (;;) {
    {
      std::lock_guard lock(mu_);
      if (stop_) return false;
    }
    PostResult r;
    try {
      r = post_(text);
    } catch (const std::exception& e) {
      r.status = 0;
      r.message = e.what();
    }
    if (isSuccess(r.status)) {
      std::lock_guard lock(mu_);
      ++stats_.sentRequests;
      stats_.sentQuads += quads;
      stats_.consecutiveFailures = 0;
      stats_.lastSuccessMicros = nowMicros();
      return true;
    }
    std::uint64_t failures = 0;
    {
      std::lock_guard lock(mu_);
      ++stats_.failedRequests;
      failures = ++stats_.consecutiveFailures;
      stats_.lastError =
          (r.status ? "HTTP " + std::to_string(r.status) + ": " : std::string()) + r.message;
    }
    if (failures == 1 || failures % 100 == 0)
      log(LogLevel::Warn, "upstream: " +
                              std::string(r.status ? "HTTP " + std::to_string(r.status)
                                                   : std::string("no answer")) +
                              " (" + r.message.substr(0, 200) + "), retrying");
    // 413, or a 400 from an upstream that says so in its own way (Virtuoso: "The length of
    // generated SQL text has exceeded 10000 lines", "memory exhausted" above ~1,500 quads).
    if ((r.status == 413 || r.status == 400) && quads > 1) {
      *tooLarge = true;
      return false;
    }
    if (!sleep(wait)) return false;
    wait = std::min(options_.backoffMax, wait * 2);
  }
}

bool Shipper::acknowledge(std::int64_t seq, std::uint64_t rows, std::uint64_t quads) {
  try {
    writer_.submit([seq](storage::WriteTxn& txn) { Outbox::acknowledge(txn, seq); }).get();
  } catch (const std::exception& e) {
    // The rows stay: the next run sends them again (replaying a batch changes nothing).
    log(LogLevel::Warn, std::string("upstream: could not remove sent rows: ") + e.what());
    return false;
  }
  outbox_->acknowledged(rows, quads);
  std::lock_guard lock(mu_);
  stats_.position = seq;
  return true;
}

bool Shipper::resync(const OutboxRow& row) {
  // From here on a change to the graph while the outbox is full needs a Resync row of its own;
  // an empty write waits out the transaction that may have decided otherwise a moment ago.
  outbox_->setShipperPosition(row.seq);
  try {
    writer_.submit([](storage::WriteTxn&) {}).get();
  } catch (const std::exception&) {
    return false;
  }
  const storage::ReadTxn txn = store_.read();
  const bool isDefault = row.quad.g == storage::kDefaultGraph;
  const std::string g =
      graphName(isDefault ? storage::Term{} : txn.decode(row.quad.g), isDefault, options_.map);
  auto decode = [&txn](storage::TermId id) { return txn.decode(id); };
  UpdateText text(options_.map, decode);
  text.addOperation(g.empty() ? "DROP SILENT DEFAULT" : "DROP SILENT GRAPH " + g);
  storage::QuadPattern pattern;
  pattern.g = row.quad.g;
  storage::QuadCursor cur = txn.scan(pattern);
  storage::Quad q;
  bool more = cur.next(q);
  while (true) {
    while (more && text.quads() < maxQuads_ && text.bytes() < options_.maxRequestBytes) {
      text.addInsert(q);
      more = cur.next(q);
    }
    const std::size_t n = text.quads();
    bool tooLarge = false;
    if (!send(text.finish(), n, &tooLarge)) {
      if (tooLarge) maxQuads_ = std::max<std::size_t>(1, maxQuads_ / 2);
      return false;  // started again from its DROP
    }
    if (!more) break;
  }
  {
    std::lock_guard lock(mu_);
    ++stats_.resyncs;
  }
  return acknowledge(row.seq, 1, 0);
}

void Shipper::loop() {
  std::int64_t after = 0;  // the last row sent (rows up to it may still await their removal)
  auto lastRecount = std::chrono::steady_clock::now() - std::chrono::hours(1);
  while (true) {
    {
      std::lock_guard lock(mu_);
      if (stop_) return;
    }
    std::vector<OutboxRow> rows;
    try {
      auto now = std::chrono::steady_clock::now();
      auto txn = writer_.read();
      if (now - lastRecount > std::chrono::seconds(10)) {
        // The in-memory counts drift when a transaction rolls back after its rows were counted.
        outbox_->recount(Outbox::count(*txn));
        lastRecount = now;
      }
      rows = Outbox::fetch(*txn, after, maxQuads_ + 1);
    } catch (const std::exception& e) {
      log(LogLevel::Warn, std::string("upstream: reading the outbox: ") + e.what());
      if (!sleep(std::chrono::seconds(1))) return;
      continue;
    }
    if (rows.empty()) {
      {
        std::lock_guard lock(mu_);
        stats_.oldestPendingMicros = 0;
      }
      outbox_->setShipperPosition(after);
      if (!sleep(options_.poll)) return;
      continue;
    }
    {
      std::lock_guard lock(mu_);
      stats_.oldestPendingMicros = rows.front().atMicros;
    }
    if (rows.front().op == OutboxOp::Resync) {
      if (resync(rows.front())) after = rows.front().seq;
      continue;
    }
    outbox_->setShipperPosition(rows.front().seq - 1);
    bool ok = false, tooLarge = false;
    std::size_t used = 0;
    std::uint64_t quads = 0;
    std::string text;
    try {
      const storage::ReadTxn txn = store_.read();  // the terms of committed rows never go
      UpdateText ut(options_.map, [&txn](storage::TermId id) { return txn.decode(id); });
      for (const OutboxRow& r : rows) {
        if (r.op == OutboxOp::Resync) break;
        if (ut.quads() >= maxQuads_ || ut.bytes() >= options_.maxRequestBytes) break;
        // One kind of operation a request (conservative: the fleet test once ended with a task's
        // Queued state left upstream after its INSERT and DELETE were shipped; a small request
        // doing both applies in order on Virtuoso 7.2, so that cause is not established).
        if (used > 0 && r.op != rows[used - 1].op) break;
        ut.add(r);
        ++used;
        if (r.op != OutboxOp::Clear) ++quads;
      }
      text = ut.finish();
    } catch (const std::exception& e) {
      log(LogLevel::Error, std::string("upstream: building a request: ") + e.what());
      if (!sleep(std::chrono::seconds(1))) return;
      continue;
    }
    ok = send(text, quads, &tooLarge);
    if (!ok) {
      if (tooLarge) {
        maxQuads_ = std::max<std::size_t>(1, maxQuads_ / 2);
        log(LogLevel::Warn, "upstream: request too large (413 or 400), requests now hold at most " +
                                std::to_string(maxQuads_) + " quads");
        continue;
      }
      return;  // stopping
    }
    const std::int64_t last = rows[used - 1].seq;
    acknowledge(last, used, quads);
    after = last;
  }
}

bool Shipper::drain(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    {
      auto txn = store_.read();
      if (Outbox::count(txn).rows == 0) return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

}  // namespace rkg::server::upstream
