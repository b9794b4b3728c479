// CommandLedger: which run-control commands a role has applied, so that each is applied once. A command is named
// by its issuer and the issuer's command id. An issuer writes the same command again whenever a new reader
// matches (lcerl-topics control), and two issuers' commands can interleave, so remembering only the last one is
// not enough. The ledger keeps the newest `capacity` names; a name older than that counts as new again.
// Not thread-safe: one role's control reader uses it.
#pragma once

#include <cstdint>
#include <deque>
#include <set>
#include <string>
#include <utility>

namespace lcerl::dds {

class CommandLedger {
 public:
  explicit CommandLedger(size_t capacity = 1024) : capacity_(capacity < 1 ? 1 : capacity) {}

  // True the first time this (issuer, command_id) is seen, and records it.
  bool FirstTime(const std::string& issuer, uint64_t command_id) {
    auto key = std::make_pair(issuer, command_id);
    if (seen_.count(key) > 0) return false;
    if (order_.size() == capacity_) {
      seen_.erase(order_.front());
      order_.pop_front();
    }
    seen_.insert(key);
    order_.push_back(std::move(key));
    return true;
  }

 private:
  const size_t capacity_;
  std::set<std::pair<std::string, uint64_t>> seen_;
  std::deque<std::pair<std::string, uint64_t>> order_;  // oldest first
};

}  // namespace lcerl::dds
