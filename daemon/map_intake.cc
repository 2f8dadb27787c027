#include "daemon/map_intake.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <sstream>
#include <type_traits>

#include "daemon/async_log.h"
#include "idl/dds_topics.h"

namespace surefoot::daemon {
namespace {

static_assert(static_cast<int>(MapRefusal::kOutOfOrder) == surefoot_MAP_OUT_OF_ORDER);
static_assert(static_cast<int>(MapRefusal::kBadVariance) == surefoot_MAP_BAD_VARIANCE);
static_assert(terrain::ElevationMap::kMaxCells == surefoot_MAX_MAP_CELLS);
static_assert(sizeof(surefoot_ElevationMap{}.frame) <= terrain::ElevationMap::kFrameCapacity);

std::int64_t RealtimeNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

MapVerdict Refuse(MapRefusal reason, const MapMessage& map, const std::ostringstream& text) {
  MapVerdict verdict;
  verdict.reason = reason;
  verdict.text = "elevation map #" + std::to_string(map.sequence_number) + ": " + text.str();
  return verdict;
}

}  // namespace

std::string_view ToString(MapRefusal reason) {
  switch (reason) {
    case MapRefusal::kAccepted: return "accepted";
    case MapRefusal::kBadSize: return "bad size";
    case MapRefusal::kBadResolution: return "bad resolution";
    case MapRefusal::kBadOrigin: return "bad origin";
    case MapRefusal::kBadHeight: return "bad height";
    case MapRefusal::kBadVariance: return "bad variance";
    case MapRefusal::kWrongFrame: return "wrong frame";
    case MapRefusal::kStale: return "stale";
    case MapRefusal::kFuture: return "from the future";
    case MapRefusal::kOutOfOrder: return "out of order";
  }
  return "unknown";
}

MapVerdict CheckMapMessage(const MapMessage& map, const config::TerrainMapConfig& limits,
                           std::int64_t now_wall_ns, std::optional<std::int64_t> last_stamp_ns) {
  std::ostringstream text;
  text.precision(9);
  constexpr std::uint64_t kMaxCells = terrain::ElevationMap::kMaxCells;
  if (map.rows < 1 || map.cols < 1 || map.rows > kMaxCells || map.cols > kMaxCells ||
      map.rows * map.cols > kMaxCells) {
    text << "rows x cols = " << map.rows << " x " << map.cols << " is out of range: 1 to "
         << kMaxCells << " cells";
    return Refuse(MapRefusal::kBadSize, map, text);
  }
  const std::uint64_t cells = map.rows * map.cols;
  if (map.num_heights != cells || map.num_variances != cells) {
    text << "heights has " << map.num_heights << " values and variances " << map.num_variances
         << ", rows x cols = " << map.rows << " x " << map.cols << " needs " << cells << " each";
    return Refuse(MapRefusal::kBadSize, map, text);
  }
  if (!(std::isfinite(map.resolution) && map.resolution >= limits.min_resolution_m &&
        map.resolution <= limits.max_resolution_m)) {
    text << "resolution = " << map.resolution << " m is out of range: [" << limits.min_resolution_m
         << ", " << limits.max_resolution_m << "] m";
    return Refuse(MapRefusal::kBadResolution, map, text);
  }
  for (int k = 0; k < 2; ++k) {
    if (!std::isfinite(map.origin_W[static_cast<std::size_t>(k)])) {
      text << "origin_W[" << k << "] = " << map.origin_W[static_cast<std::size_t>(k)]
           << " is not a finite number";
      return Refuse(MapRefusal::kBadOrigin, map, text);
    }
  }
  if (map.frame != limits.frame) {
    text << "frame = '" << map.frame << "' is not the controller's frame '" << limits.frame << "'";
    return Refuse(MapRefusal::kWrongFrame, map, text);
  }
  for (std::uint64_t i = 0; i < cells; ++i) {
    const float h = map.heights[i];
    if (std::isnan(h)) continue;  // unknown: allowed
    if (!(std::abs(h) <= limits.max_abs_height_m)) {
      text << "heights[" << i << "] = " << h << " m is out of range: NaN (unknown) or within +-"
           << limits.max_abs_height_m << " m";
      return Refuse(MapRefusal::kBadHeight, map, text);
    }
    const float v = map.variances[i];
    if (!(std::isfinite(v) && v >= 0.0F)) {
      text << "variances[" << i << "] = " << v << " m^2 for the known height " << h
           << " m: a known height needs a finite variance >= 0";
      return Refuse(MapRefusal::kBadVariance, map, text);
    }
  }
  // In long double (64-bit mantissa, exact for any int64): an absurd stamp must not overflow.
  const auto age_s = static_cast<double>(
      (static_cast<long double>(now_wall_ns) - static_cast<long double>(map.stamp_ns)) * 1e-9L);
  if (age_s > limits.max_age_s) {
    text << "stamp_ns = " << map.stamp_ns << " is " << age_s << " s old: at most "
         << limits.max_age_s << " s";
    return Refuse(MapRefusal::kStale, map, text);
  }
  if (-age_s > limits.max_future_s) {
    text << "stamp_ns = " << map.stamp_ns << " is " << -age_s
         << " s ahead of the daemon's clock: at most " << limits.max_future_s << " s";
    return Refuse(MapRefusal::kFuture, map, text);
  }
  if (last_stamp_ns && map.stamp_ns <= *last_stamp_ns) {
    text << "stamp_ns = " << map.stamp_ns
         << " is not after the last map taken (stamp_ns = " << *last_stamp_ns << ")";
    return Refuse(MapRefusal::kOutOfOrder, map, text);
  }
  return {};
}

MapIntake::MapIntake(const config::TerrainMapConfig& limits, MapSource& sink,
                     ControllerClock controller_now, bool log, WallClock wall_now)
    : limits_(limits),
      sink_(sink),
      controller_now_(std::move(controller_now)),
      wall_now_(wall_now ? std::move(wall_now) : WallClock(RealtimeNs)),
      log_(log) {}

bool MapIntake::Take(const MapMessage& map) {
  received_.fetch_add(1, std::memory_order_relaxed);
  const std::int64_t now_wall = wall_now_();
  const MapVerdict verdict = CheckMapMessage(map, limits_, now_wall, last_stamp_ns_);
  if (verdict.reason != MapRefusal::kAccepted) {
    const auto r = static_cast<std::size_t>(verdict.reason);
    refused_.fetch_add(1, std::memory_order_relaxed);
    by_reason_[r].fetch_add(1, std::memory_order_relaxed);
    last_refusal_.store(static_cast<std::uint8_t>(verdict.reason), std::memory_order_relaxed);
    // Once per reason: a broken mapper at 10 Hz must not flood the log (Telemetry.maps counts).
    if (log_ && !logged_[r]) {
      logged_[r] = true;
      // Through the daemon's log: a slow stderr must not hold up the dds thread.
      AsyncLog::Instance().Printf(
          "surefootd: map intake: refused (%s): %s (further maps refused for this reason are "
          "counted in telemetry, not logged)",
          std::string(ToString(verdict.reason)).c_str(), verdict.text.c_str());
    }
    return false;
  }
  terrain::ElevationMap& out = sink_.BeginWrite();
  out.SetFrameName(map.frame);
  out.sequence = map.sequence_number;
  out.stamp = controller_now_() - std::chrono::nanoseconds(now_wall - map.stamp_ns);
  out.origin_x = map.origin_W[0];
  out.origin_y = map.origin_W[1];
  out.resolution = map.resolution;
  out.rows = static_cast<int>(map.rows);
  out.cols = static_cast<int>(map.cols);
  std::copy_n(map.heights, map.num_heights, out.heights.begin());
  std::copy_n(map.variances, map.num_variances, out.variances.begin());
  sink_.Publish();
  last_stamp_ns_ = map.stamp_ns;
  accepted_.fetch_add(1, std::memory_order_relaxed);
  last_accepted_.store(map.sequence_number, std::memory_order_relaxed);
  return true;
}

bool MapIntake::Take(const surefoot_ElevationMap& sample) {
  MapMessage map;
  map.stamp_ns = sample.stamp_ns;
  map.sequence_number = sample.sequence_number;
  map.frame = std::string_view(sample.frame, strnlen(sample.frame, sizeof sample.frame));
  map.resolution = sample.resolution;
  map.origin_W = {sample.origin_W[0], sample.origin_W[1]};
  map.rows = sample.rows;
  map.cols = sample.cols;
  map.heights = sample.heights._buffer;
  map.num_heights = sample.heights._length;
  map.variances = sample.variances._buffer;
  map.num_variances = sample.variances._length;
  return Take(map);
}

MapIntakeStats MapIntake::stats() const {
  MapIntakeStats s;
  s.received = received_.load(std::memory_order_relaxed);
  s.accepted = accepted_.load(std::memory_order_relaxed);
  s.refused = refused_.load(std::memory_order_relaxed);
  s.last_accepted_sequence = last_accepted_.load(std::memory_order_relaxed);
  s.last_refusal = static_cast<MapRefusal>(last_refusal_.load(std::memory_order_relaxed));
  for (std::size_t r = 0; r < s.refused_by_reason.size(); ++r) {
    s.refused_by_reason[r] = by_reason_[r].load(std::memory_order_relaxed);
  }
  return s;
}

}  // namespace surefoot::daemon
