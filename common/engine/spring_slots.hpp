// The kernel's tangential springs, one slot per candidate of the neighbour list (grain pairs,
// grain-bottom pairs), so that a contact reads and writes its spring by the slot its candidate
// record carries (near subsets copy the records, and with them the slot).
//
// A slot is live while its contact touches: it holds the step of its last evaluation, and a
// contact evaluated at step n whose slot was evaluated at n - 1 continues its spring; any other
// stamp starts a new one (the pair separated in between, or never touched). So a contact that
// ends needs no pass to clear it. Keys are grouped by grain i in ascending order (pairs also by
// j; a grain's bottom spheres in the list's order, which wraps from the last sphere to 0). At a
// list build the slots follow their contacts to the new list, by key: both lists are sorted by (i,
// j), so a merge in O(n) (a grain's few bottom spheres are matched among themselves).
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/contact_history.hpp"
#include "engine/neighbor_list.hpp"

namespace granlab {

struct SpringSlot {
  double force = 0;                                      // elastic tangential force, N
  std::int64_t stamp = kNever;                           // step of the last evaluation
  static constexpr std::int64_t kNever = INT64_MIN / 4;  // survives any clock shift
};

// The vector passes (linear_pairs_avx512.hpp) read a slot as two 8-byte words.
static_assert(sizeof(SpringSlot) == 16 && offsetof(SpringSlot, stamp) == 8);

class SpringSlots {
 public:
  // Before a force call: when the list was rebuilt, moves every slot to its contact's new place.
  void follow(const NeighborList& nl) {
    if (&nl == list_ && nl.builds() == build_) return;
    std::vector<std::uint64_t> pair_keys(nl.pair_count()), bottom_keys(nl.bottom_pair_count());
    for (std::size_t k = 0; k < pair_keys.size(); ++k)
      pair_keys[k] = contact_key(nl.pair_i[k], nl.pair_j[k]);
    for (std::size_t k = 0; k < bottom_keys.size(); ++k)
      bottom_keys[k] = contact_key(nl.bottom_i[k], nl.bottom_sphere[k]);
    pairs_ = carried(pair_keys_, pairs_, pair_keys);
    bottom_ = carried(bottom_keys_, bottom_, bottom_keys);
    pair_keys_ = std::move(pair_keys);
    bottom_keys_ = std::move(bottom_keys);
    list_ = &nl;
    build_ = nl.builds();
  }

  SpringSlot* pairs() { return pairs_.data(); }
  SpringSlot* bottom() { return bottom_.data(); }

  // The springs of the contacts evaluated at `step` (the last one), by key.
  ContactHistory history(std::int64_t step) const {
    ContactHistory h;
    for (std::size_t k = 0; k < pairs_.size(); ++k)
      if (pairs_[k].stamp == step) {
        h.pair_keys.push_back(pair_keys_[k]);
        h.pair_force.push_back(pairs_[k].force);
      }
    for (std::size_t k = 0; k < bottom_.size(); ++k)
      if (bottom_[k].stamp == step) {
        h.bottom_keys.push_back(bottom_keys_[k]);
        h.bottom_force.push_back(bottom_[k].force);
      }
    return h;
  }

  // Replaces every spring by h's, as evaluated at `step` (the list nl must hold its contacts:
  // one built at the positions they touched at). Throws std::invalid_argument otherwise.
  void restore(const ContactHistory& h, std::int64_t step, const NeighborList& nl) {
    list_ = nullptr;
    pair_keys_.clear();
    bottom_keys_.clear();
    pairs_.clear();
    bottom_.clear();
    follow(nl);
    place(h.pair_keys, h.pair_force, pair_keys_, pairs_, step, "grain pair");
    place(h.bottom_keys, h.bottom_force, bottom_keys_, bottom_, step, "grain-bottom");
  }

  // The clock was moved from `now` by `by` (Simulation::reset_clock): the springs evaluated at
  // `now` move with it; any other is forgotten, since "the step before" has no meaning across
  // the move (a contact that touched before `now` but not at it has ended).
  void shift_clock(std::int64_t now, std::int64_t by) {
    for (auto* v : {&pairs_, &bottom_})
      for (SpringSlot& s : *v) s.stamp = s.stamp == now ? now + by : SpringSlot::kNever;
  }

 private:
  // The slots of `old_keys` at their places among `keys` (both sorted by grain i; within a
  // grain, pairs are sorted by j, bottom spheres not: the few of one grain are searched).
  static std::vector<SpringSlot> carried(const std::vector<std::uint64_t>& old_keys,
                                         const std::vector<SpringSlot>& old,
                                         const std::vector<std::uint64_t>& keys) {
    std::vector<SpringSlot> out(keys.size());
    std::size_t a = 0;  // first old slot of the current grain
    for (std::size_t k = 0; k < keys.size(); ++k) {
      const std::uint64_t grain = keys[k] >> 32;
      while (a < old_keys.size() && (old_keys[a] >> 32) < grain) ++a;
      for (std::size_t b = a; b < old_keys.size() && (old_keys[b] >> 32) == grain; ++b)
        if (old_keys[b] == keys[k]) {
          out[k] = old[b];
          break;
        }
    }
    return out;
  }

  static void place(const std::vector<std::uint64_t>& keys, const std::vector<double>& force,
                    const std::vector<std::uint64_t>& slot_keys, std::vector<SpringSlot>& slots,
                    std::int64_t step, const char* what) {
    if (keys.size() != force.size())
      throw std::invalid_argument("contact history: " + std::to_string(keys.size()) + " " + what +
                                  " keys for " + std::to_string(force.size()) + " springs");
    std::size_t a = 0;
    for (std::size_t q = 0; q < keys.size(); ++q) {
      const std::uint64_t grain = keys[q] >> 32;
      while (a < slot_keys.size() && (slot_keys[a] >> 32) < grain) ++a;
      std::size_t b = a;
      while (b < slot_keys.size() && (slot_keys[b] >> 32) == grain && slot_keys[b] != keys[q]) ++b;
      if (b == slot_keys.size() || slot_keys[b] != keys[q])
        throw std::invalid_argument(std::string("contact history: a ") + what + " spring (grain " +
                                    std::to_string(grain) + ", partner " +
                                    std::to_string(keys[q] & 0xffffffffu) +
                                    ") is not among this layer's candidate contacts");
      slots[b] = {force[q], step};
    }
  }

  const NeighborList* list_ = nullptr;
  std::int64_t build_ = -1;
  std::vector<std::uint64_t> pair_keys_, bottom_keys_;
  std::vector<SpringSlot> pairs_, bottom_;
};

}  // namespace granlab
