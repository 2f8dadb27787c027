#pragma once
/// @file
/// A QoS builder over Cyclone's dds_qos_t: a value (copyable), with chainable setters.
///
///   const Qos qos = Qos().Reliable().KeepLast(16).TransientLocal().Partition("aliengo");

#include <dds/dds.h>

#include <chrono>
#include <string>

namespace surefoot::dds {

/// Cyclone's duration for `duration`; nanoseconds::max() is DDS_INFINITY.
dds_duration_t ToDuration(std::chrono::nanoseconds duration);

enum class Liveliness { kAutomatic, kManualByParticipant, kManualByTopic };

class Qos {
 public:
  Qos();
  Qos(const Qos& other);
  Qos& operator=(const Qos& other);
  ~Qos();

  /// Reliable delivery; a writer whose history is full blocks up to `max_blocking`.
  Qos& Reliable(std::chrono::nanoseconds max_blocking = std::chrono::milliseconds(100));
  Qos& BestEffort();
  /// Keep the latest `depth` (>= 1) samples per instance.
  Qos& KeepLast(int depth);
  Qos& KeepAll();
  Qos& Volatile();
  /// A writer keeps the latest `late_joiner_depth` (>= 1) samples per instance for readers that
  /// match later. Cyclone keeps that many (the durability service's history), not the writer's
  /// KeepLast depth: with the default 1 a reader that matched a burst late got its last sample.
  Qos& TransientLocal(int late_joiner_depth = 1);
  /// Writer: the lease it offers; reader: the longest lease it accepts (the offered kind must be
  /// at least the requested one: automatic < manual by participant < manual by topic).
  Qos& WithLiveliness(Liveliness kind, std::chrono::nanoseconds lease);
  /// The single partition `name`.
  Qos& Partition(const std::string& name);
  /// Each instance is written at least once per `period` (a reader expects it).
  Qos& Deadline(std::chrono::nanoseconds period);

  const dds_qos_t* get() const { return qos_; }

 private:
  dds_qos_t* qos_;
};

}  // namespace surefoot::dds
