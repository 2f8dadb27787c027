#include "idl/dds_qos.h"

#include <algorithm>
#include <new>
#include <stdexcept>

namespace surefoot::dds {
namespace {

dds_qos_t* CreateOrThrow() {
  dds_qos_t* qos = dds_create_qos();
  if (qos == nullptr) throw std::bad_alloc();
  return qos;
}

}  // namespace

dds_duration_t ToDuration(std::chrono::nanoseconds duration) {
  return duration == std::chrono::nanoseconds::max() ? DDS_INFINITY : duration.count();
}

Qos::Qos() : qos_(CreateOrThrow()) {}

Qos::Qos(const Qos& other) : qos_(CreateOrThrow()) { dds_copy_qos(qos_, other.qos_); }

Qos& Qos::operator=(const Qos& other) {
  if (this != &other) {
    dds_reset_qos(qos_);
    dds_copy_qos(qos_, other.qos_);
  }
  return *this;
}

Qos::~Qos() { dds_delete_qos(qos_); }

Qos& Qos::Reliable(std::chrono::nanoseconds max_blocking) {
  dds_qset_reliability(qos_, DDS_RELIABILITY_RELIABLE, ToDuration(max_blocking));
  return *this;
}

Qos& Qos::BestEffort() {
  dds_qset_reliability(qos_, DDS_RELIABILITY_BEST_EFFORT, 0);
  return *this;
}

Qos& Qos::KeepLast(int depth) {
  if (depth < 1) throw std::invalid_argument("history depth " + std::to_string(depth) + " < 1");
  dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, depth);
  return *this;
}

Qos& Qos::KeepAll() {
  dds_qset_history(qos_, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  return *this;
}

Qos& Qos::Volatile() {
  dds_qset_durability(qos_, DDS_DURABILITY_VOLATILE);
  return *this;
}

Qos& Qos::TransientLocal(int late_joiner_depth) {
  dds_qset_durability(qos_, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_durability_service(qos_, 0, DDS_HISTORY_KEEP_LAST, std::max(1, late_joiner_depth),
                              DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  return *this;
}

Qos& Qos::WithLiveliness(Liveliness kind, std::chrono::nanoseconds lease) {
  dds_liveliness_kind_t dds_kind = DDS_LIVELINESS_AUTOMATIC;
  switch (kind) {
    case Liveliness::kAutomatic: dds_kind = DDS_LIVELINESS_AUTOMATIC; break;
    case Liveliness::kManualByParticipant: dds_kind = DDS_LIVELINESS_MANUAL_BY_PARTICIPANT; break;
    case Liveliness::kManualByTopic: dds_kind = DDS_LIVELINESS_MANUAL_BY_TOPIC; break;
  }
  dds_qset_liveliness(qos_, dds_kind, ToDuration(lease));
  return *this;
}

Qos& Qos::Partition(const std::string& name) {
  dds_qset_partition1(qos_, name.c_str());
  return *this;
}

Qos& Qos::Deadline(std::chrono::nanoseconds period) {
  dds_qset_deadline(qos_, ToDuration(period));
  return *this;
}

}  // namespace surefoot::dds
