// SPDX-License-Identifier: MIT
// The root tick, cancellation and the tree's description.
#include "executor/bt/tree.h"

namespace rkg::executor::bt {

Tree::Tree(std::unique_ptr<Node> root, std::vector<const Node*> nodes, TreeOptions options)
    : root_(std::move(root)),
      nodes_(std::move(nodes)),
      clock_(options.clock != nullptr ? options.clock : &SteadyClock::instance()),
      observer_(options.observer) {}

Tree::Tree(Tree&&) noexcept = default;
Tree& Tree::operator=(Tree&&) noexcept = default;
Tree::~Tree() = default;

TickContext Tree::context(Clock::TimePoint now) {
  TickContext ctx(blackboard_, *clock_, now, ticks_);
  if (observer_ != nullptr) ctx.trace_ = &trace_;
  return ctx;
}

Status Tree::tick() {
  const Clock::TimePoint now = clock_->now();
  TickContext ctx = context(now);
  if (observer_ != nullptr) trace_.begin(ticks_, now, false);
  Status s;
  try {
    s = root_->tick(ctx);
  } catch (...) {
    ++ticks_;
    ctx.trace_ = nullptr;
    try {
      root_->halt(ctx);
    } catch (...) {  // the first exception is the one worth reporting
    }
    throw;
  }
  ++ticks_;
  if (observer_ != nullptr) observer_->onTick(trace_);
  return s;
}

void Tree::halt() {
  const bool running = root_->status() == Status::Running;
  const Clock::TimePoint now = clock_->now();
  TickContext ctx = context(now);
  if (observer_ != nullptr) trace_.begin(ticks_, now, true);
  root_->halt(ctx);
  if (running && observer_ != nullptr) observer_->onHalt(trace_);
}

const Node* Tree::find(std::string_view name) const {
  for (const Node* n : nodes_) {
    if (n->name() == name) return n;
  }
  return nullptr;
}

namespace {

NodeSpec describe(const Node& node) {
  NodeSpec spec{node.type(), node.name(), node.params(), {}};
  spec.children.reserve(node.childCount());
  for (std::size_t i = 0; i < node.childCount(); ++i)
    spec.children.push_back(describe(node.child(i)));
  return spec;
}

}  // namespace

NodeSpec Tree::spec() const { return describe(*root_); }

}  // namespace rkg::executor::bt
