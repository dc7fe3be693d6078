#include "jobs/settle_once.hpp"

#include <chrono>

#include <spdlog/spdlog.h>

#include "engine/engine_version.hpp"

namespace granlab::daemon {

void SettleOnce::Claim::release() {
  if (!owner_) return;
  {
    std::lock_guard lock(owner_->mutex_);
    owner_->settling_.erase(key_);
  }
  owner_->released_.notify_all();
  owner_ = nullptr;
}

SettleOnce::Turn SettleOnce::take_turn(const std::string& key, const std::atomic<bool>& cancel) {
  {
    std::unique_lock lock(mutex_);
    // A cancel is not a notification: look at it every 100 ms.
    while (settling_.contains(key)) {
      if (cancel.load()) return {};
      released_.wait_for(lock, std::chrono::milliseconds(100));
    }
    settling_.insert(key);
  }
  Turn turn{std::nullopt, Claim(this, key)};
  SettledLayerLookup found = store_.find(key, kEngineVersion);
  if (found.layer) {
    turn.layer = std::move(found.layer);
    turn.claim.release();
  } else if (!found.defect.empty()) {
    spdlog::warn(
        "settled layer {} in the store does not decode ({}): settling it again to "
        "replace it",
        key, found.defect);
  }
  return turn;
}

void SettleOnce::publish(const SettledLayer& layer, Claim& claim) {
  try {
    store_.put(layer, kEngineVersion);
  } catch (const std::exception& e) {
    spdlog::warn("settled layer {} not stored ({}): later runs of its key settle again", layer.key,
                 e.what());
  }
  claim.release();
}

}  // namespace granlab::daemon
