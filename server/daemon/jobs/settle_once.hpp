// One settling per settle key at a time (issue 19, "Settle once"): the runs of a sweep or an
// f_c search share one settled layer. The first run of a key that is not stored claims it,
// settles and stores the layer; the others wait for the claim and then start from the stored
// layer, or, if the first run ended without one, the next claims it and settles itself.
#pragma once

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_set>
#include <utility>

#include "engine/settled_layer.hpp"
#include "store/settled_layer_store.hpp"

namespace granlab::daemon {

class SettleOnce {
 public:
  explicit SettleOnce(SettledLayerStore& store) : store_(store) {}

  // The right to settle a key; released when dropped (the run ended without a layer) or when
  // its layer is published.
  class Claim {
   public:
    Claim() = default;
    Claim(SettleOnce* owner, std::string key) : owner_(owner), key_(std::move(key)) {}
    Claim(Claim&& o) noexcept : owner_(std::exchange(o.owner_, nullptr)), key_(std::move(o.key_)) {}
    Claim& operator=(Claim&&) = delete;
    ~Claim() { release(); }
    void release();
    bool held() const { return owner_ != nullptr; }

   private:
    SettleOnce* owner_ = nullptr;
    std::string key_;
  };

  struct Turn {
    std::optional<SettledLayer> layer;  // stored: start from it
    Claim claim;                        // else held: settle, then publish()
  };

  // Waits while another run settles the key. A cancelled run stops waiting with neither a
  // layer nor a claim (its engine stops at its first check). A stored row that does not
  // decode is logged and settled again (publish() then replaces it).
  Turn take_turn(const std::string& key, const std::atomic<bool>& cancel);
  // Stores the layer (a store error is logged: the run goes on) and releases the claim.
  void publish(const SettledLayer& layer, Claim& claim);

 private:
  SettledLayerStore& store_;
  std::mutex mutex_;
  std::condition_variable released_;
  std::unordered_set<std::string> settling_;  // keys claimed now
};

}  // namespace granlab::daemon
