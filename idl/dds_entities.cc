#include "idl/dds_entities.h"

#include <algorithm>
#include <cstring>

#include <cstdlib>
#include <mutex>

#include "idl/dds_default_config.h"

namespace surefoot::dds {

DdsError::DdsError(const std::string& call, dds_return_t code)
    : std::runtime_error(call + " failed: " + dds_strretcode(code)), code_(code) {}

dds_return_t Check(dds_return_t result, const char* call) {
  if (result < 0) throw DdsError(call, result);
  return result;
}

const char* DefaultConfig() { return kDefaultConfigXml; }

bool UseLoopbackIfUnconfigured() {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (uri != nullptr && uri[0] != '\0') return false;
  return setenv("CYCLONEDDS_URI", DefaultConfig(), 1) == 0;
}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = std::exchange(other.handle_, 0);
  }
  return *this;
}

Entity::~Entity() {
  // A child whose participant went first is already deleted: nothing to report then.
  if (handle_ > 0) dds_delete(handle_);
}

void Entity::SetStatusMask(std::uint32_t mask) const {
  Check(dds_set_status_mask(handle_, mask), "dds_set_status_mask");
}

Domain::Domain(dds_domainid_t id, const std::string& config)
    : Entity(Check(dds_create_domain(id, config.c_str()), "dds_create_domain")), id_(id) {}

namespace {
dds_entity_t CreateParticipant(dds_domainid_t domain, const Qos* qos) {
  UseLoopbackIfUnconfigured();
  return Check(dds_create_participant(domain, qos != nullptr ? qos->get() : nullptr, nullptr),
               "dds_create_participant");
}
}  // namespace

Participant::Participant(dds_domainid_t domain, const Qos* qos)
    : Entity(CreateParticipant(domain, qos)) {}

void Participant::AssertLiveliness() const {
  Check(dds_assert_liveliness(handle()), "dds_assert_liveliness");
}

Listener::Listener() : listener_(dds_create_listener(this)) {
  if (listener_ == nullptr) throw std::bad_alloc();
}

Listener::~Listener() { dds_delete_listener(listener_); }

void Listener::OnLivelinessChanged(LivelinessFn fn) {
  liveliness_ = std::move(fn);
  dds_lset_liveliness_changed(listener_, &Listener::LivelinessThunk);
}

void Listener::OnRequestedIncompatibleQos(IncompatibleQosFn fn) {
  incompatible_qos_ = std::move(fn);
  dds_lset_requested_incompatible_qos(listener_, &Listener::IncompatibleQosThunk);
}

void Listener::OnDataAvailable(DataAvailableFn fn) {
  data_available_ = std::move(fn);
  dds_lset_data_available(listener_, &Listener::DataAvailableThunk);
}

void Listener::DataAvailableThunk(dds_entity_t reader, void* arg) {
  static_cast<Listener*>(arg)->data_available_(reader);
}

void Listener::IncompatibleQosThunk(dds_entity_t /*reader*/,
                                    const dds_requested_incompatible_qos_status_t status,
                                    void* arg) {
  static_cast<Listener*>(arg)->incompatible_qos_(status);
}

void Listener::LivelinessThunk(dds_entity_t /*reader*/,
                               const dds_liveliness_changed_status_t status, void* arg) {
  static_cast<Listener*>(arg)->liveliness_(status);
}

namespace {

std::vector<ParticipantKey> MatchedParticipants(dds_entity_t entity, bool of_readers) {
  std::array<dds_instance_handle_t, 64> handles{};
  const dds_return_t count =
      of_readers ? dds_get_matched_subscriptions(entity, handles.data(), handles.size())
                 : dds_get_matched_publications(entity, handles.data(), handles.size());
  std::vector<ParticipantKey> keys;
  for (dds_return_t i = 0; i < std::min<dds_return_t>(count, handles.size()); ++i) {
    dds_builtintopic_endpoint_t* endpoint =
        of_readers ? dds_get_matched_subscription_data(entity, handles[static_cast<std::size_t>(i)])
                   : dds_get_matched_publication_data(entity, handles[static_cast<std::size_t>(i)]);
    if (endpoint == nullptr) continue;  // unmatched meanwhile
    ParticipantKey key{};
    std::memcpy(key.data(), endpoint->participant_key.v, key.size());
    keys.push_back(key);
    dds_builtintopic_free_endpoint(endpoint);
  }
  return keys;
}

}  // namespace

std::vector<ParticipantKey> MatchedReaderParticipants(dds_entity_t writer) {
  return MatchedParticipants(writer, true);
}

std::vector<ParticipantKey> MatchedWriterParticipants(dds_entity_t reader) {
  return MatchedParticipants(reader, false);
}

namespace detail {

bool WaitForMatch(dds_entity_t entity, std::uint32_t status, int count,
                  std::chrono::nanoseconds timeout, const std::function<int()>& get_count) {
  const dds_time_t deadline = dds_time() + timeout.count();
  if (get_count() >= count) return true;
  // A private waitset on the entity's status condition: woken by each match change.
  const dds_entity_t participant = Check(dds_get_participant(entity), "dds_get_participant");
  const Entity waitset(Check(dds_create_waitset(participant), "dds_create_waitset"));
  Check(dds_set_status_mask(entity, status), "dds_set_status_mask");
  Check(dds_waitset_attach(waitset.handle(), entity, 0), "dds_waitset_attach");
  bool matched = false;
  while (true) {
    matched = get_count() >= count;
    if (matched || dds_time() >= deadline) break;
    Check(dds_waitset_wait_until(waitset.handle(), nullptr, 0, deadline), "dds_waitset_wait_until");
  }
  dds_waitset_detach(waitset.handle(), entity);
  return matched;
}

}  // namespace detail

ReadCondition::ReadCondition(const Entity& reader, std::uint32_t mask)
    : Entity(Check(dds_create_readcondition(reader.handle(), mask), "dds_create_readcondition")) {}

GuardCondition::GuardCondition(const Participant& participant)
    : Entity(Check(dds_create_guardcondition(participant.handle()), "dds_create_guardcondition")) {}

void GuardCondition::Trigger() const {
  Check(dds_set_guardcondition(handle(), true), "dds_set_guardcondition");
}

bool GuardCondition::Take() const {
  bool triggered = false;
  Check(dds_take_guardcondition(handle(), &triggered), "dds_take_guardcondition");
  return triggered;
}

WaitSet::WaitSet(const Participant& participant)
    : Entity(Check(dds_create_waitset(participant.handle()), "dds_create_waitset")) {
  // Attached to itself, so that SetTrigger wakes it.
  Check(dds_waitset_attach(handle(), handle(), kTriggerId), "dds_waitset_attach");
}

void WaitSet::Attach(const Entity& entity, dds_attach_t id) const {
  Check(dds_waitset_attach(handle(), entity.handle(), id), "dds_waitset_attach");
}

void WaitSet::Detach(const Entity& entity) const {
  Check(dds_waitset_detach(handle(), entity.handle()), "dds_waitset_detach");
}

int WaitSet::Wait(std::chrono::nanoseconds timeout, std::span<dds_attach_t> triggered) const {
  const dds_duration_t relative = timeout.count() < 0 ? 0 : ToDuration(timeout);
  return Check(dds_waitset_wait(handle(), triggered.data(), triggered.size(), relative),
               "dds_waitset_wait");
}

void WaitSet::SetTrigger(bool trigger) const {
  Check(dds_waitset_set_trigger(handle(), trigger), "dds_waitset_set_trigger");
}

}  // namespace surefoot::dds
