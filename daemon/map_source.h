#pragma once
/// @file
/// The hand-off of elevation maps to the controller: the latest terrain::ElevationMap from one
/// writer thread (the DDS map intake, daemon/map_intake.h, on the `dds` thread; or the
/// simulator's ray caster, sim/elevation_map.h, on the thread that steps the world) to one reader
/// thread (the probing state machine's SEND step, which hands it to the VFA, terrain/vfa.h).
/// Wait-free on both sides (a TripleBuffer, daemon/wait_free.h); the writer fills its slot in
/// place, so a map is never copied through the hand-off.
///
/// Header-only, so that the DDS bridge's library and the simulator's can write into it.

#include <atomic>
#include <cstdint>

#include "daemon/wait_free.h"
#include "terrain/elevation_map.h"

namespace surefoot::daemon {

/// An identity (non-copyable): about 1.5 MiB (three maps), so make it with std::make_unique.
/// Construction allocates nothing but the object itself; every call after it is real-time safe.
class MapSource {
 public:
  MapSource() = default;
  MapSource(const MapSource&) = delete;
  MapSource& operator=(const MapSource&) = delete;

  /// Writer: the slot to fill in place (it holds a map published two or more times ago, or an
  /// empty one). Fill every field the reader needs, then Publish.
  terrain::ElevationMap& BeginWrite() noexcept { return maps_.back(); }
  /// Writer: makes the slot filled since BeginWrite the latest map.
  void Publish() noexcept {
    maps_.Publish();
    published_.fetch_add(1, std::memory_order_relaxed);
  }

  /// Reader: the latest published map, or nullptr before the first (or when the latest one is
  /// empty). The map stays valid and unchanged until this reader's next call to Latest.
  const terrain::ElevationMap* Latest() noexcept {
    maps_.Fetch();
    const terrain::ElevationMap& map = maps_.latest();
    return map.empty() ? nullptr : &map;
  }

  /// Any thread: maps published so far.
  std::uint64_t published() const noexcept { return published_.load(std::memory_order_relaxed); }

 private:
  TripleBuffer<terrain::ElevationMap> maps_;
  std::atomic<std::uint64_t> published_{0};
};

}  // namespace surefoot::daemon
