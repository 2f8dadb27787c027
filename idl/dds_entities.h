#pragma once
/// @file
/// A thin RAII wrapper over Cyclone DDS's C API (Debian 12 ships no C++ API): entities that
/// delete themselves, typed readers and writers over the idlc-generated C types, waitsets,
/// conditions and listeners. Setup calls throw DdsError with the call and Cyclone's return code;
/// per-sample calls (Write, TakeEach) report a status. Namespace surefoot::dds (folder idl/).
///
/// Every entity is an identity: movable, not copyable. Deleting a participant deletes its
/// children in Cyclone, so declare children after their participant (C++ destroys them first).

#include <dds/dds.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "idl/dds_qos.h"

namespace surefoot::dds {

/// A DDS call failed: what() names the call and gives Cyclone's text for the code.
class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& call, dds_return_t code);
  dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

/// Returns `result` if it is >= 0 (a handle or a count), else throws DdsError naming `call`.
dds_return_t Check(dds_return_t result, const char* call);

/// The configuration that applies when CYCLONEDDS_URI is unset or empty: the content of
/// config/dds/cyclonedds-loopback.xml (loopback only, unicast discovery).
const char* DefaultConfig();

/// Sets CYCLONEDDS_URI to DefaultConfig() if it is unset or empty, so that nothing reaches a
/// network unless a deployment names its interface. Idempotent; call before the first domain or
/// participant (Participant's constructor does). Returns true if it set the variable.
bool UseLoopbackIfUnconfigured();

/// Owner of one DDS entity handle: deletes it on destruction. Movable, not copyable.
class Entity {
 public:
  Entity() = default;
  /// Takes ownership of `handle` (> 0).
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
  Entity& operator=(Entity&& other) noexcept;
  ~Entity();

  dds_entity_t handle() const { return handle_; }
  /// Enables only the statuses in `mask` (DDS_..._STATUS bits) for status conditions.
  void SetStatusMask(std::uint32_t mask) const;

 private:
  dds_entity_t handle_ = 0;
};

/// A domain created with an explicit configuration (Cyclone's dds_create_domain): several in one
/// process, each with its own configuration (identity, ExternalDomainId), talk to each other over
/// the network as separate processes would. Deleting it deletes its participants.
class Domain : public Entity {
 public:
  /// `config`: file URIs and/or XML fragments, comma-separated, as CYCLONEDDS_URI takes them.
  /// Throws DdsError (e.g. for a configuration Cyclone refuses, or an id already in use).
  Domain(dds_domainid_t id, const std::string& config);
  dds_domainid_t id() const { return id_; }

 private:
  dds_domainid_t id_;
};

/// A domain participant. Calls UseLoopbackIfUnconfigured() first.
class Participant : public Entity {
 public:
  /// Throws DdsError (a bad configuration, or a security plugin that refuses its identity).
  explicit Participant(dds_domainid_t domain = DDS_DOMAIN_DEFAULT, const Qos* qos = nullptr);
  /// Asserts the liveliness of this participant's MANUAL_BY_PARTICIPANT writers.
  void AssertLiveliness() const;
};

/// Callbacks on a reader's or writer's status changes. They run on Cyclone's threads, so they
/// must be quick and thread-safe. An identity that must outlive the entities it is given to.
class Listener {
 public:
  using LivelinessFn = std::function<void(const dds_liveliness_changed_status_t&)>;
  /// A writer did not match for a QoS policy (Cyclone counts partition mismatches too).
  using IncompatibleQosFn = std::function<void(const dds_requested_incompatible_qos_status_t&)>;
  /// Samples arrived at `reader`: called on the thread that delivered them, before any waitset
  /// sees them (Cyclone serialises the calls for one reader).
  using DataAvailableFn = std::function<void(dds_entity_t reader)>;

  Listener();
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;
  ~Listener();

  /// Set before the listener is given to an entity.
  void OnLivelinessChanged(LivelinessFn fn);
  void OnRequestedIncompatibleQos(IncompatibleQosFn fn);
  void OnDataAvailable(DataAvailableFn fn);
  const dds_listener_t* get() const { return listener_; }

 private:
  static void LivelinessThunk(dds_entity_t reader, const dds_liveliness_changed_status_t status,
                              void* arg);
  static void IncompatibleQosThunk(dds_entity_t reader,
                                   const dds_requested_incompatible_qos_status_t status, void* arg);
  static void DataAvailableThunk(dds_entity_t reader, void* arg);
  dds_listener_t* listener_;
  LivelinessFn liveliness_;
  IncompatibleQosFn incompatible_qos_;
  DataAvailableFn data_available_;
};

/// Maps a generated C type to its topic: specialised in idl/dds_topics.h for each Surefoot type
/// with `static constexpr const char* kName` and `static const dds_topic_descriptor_t*
/// Descriptor()`.
template <typename T>
struct TopicTraits;

/// The topic of T (TopicTraits<T>) in a participant.
template <typename T>
class Topic : public Entity {
 public:
  explicit Topic(const Participant& participant)
      : Entity(Check(dds_create_topic(participant.handle(), TopicTraits<T>::Descriptor(),
                                      TopicTraits<T>::kName, nullptr, nullptr),
                     "dds_create_topic")) {}
};

/// The GUID of a participant (dds_guid_t's bytes).
using ParticipantKey = std::array<std::uint8_t, 16>;
/// The participants of the readers matched to `writer` now (one entry per reader).
std::vector<ParticipantKey> MatchedReaderParticipants(dds_entity_t writer);
/// The participants of the writers matched to `reader` now (one entry per writer).
std::vector<ParticipantKey> MatchedWriterParticipants(dds_entity_t reader);

namespace detail {
/// Waits until `get_count()` >= `count` or `timeout` passes, waking on `entity`'s `status`.
bool WaitForMatch(dds_entity_t entity, std::uint32_t status, int count,
                  std::chrono::nanoseconds timeout, const std::function<int()>& get_count);
}  // namespace detail

/// A writer of T.
template <typename T>
class Writer : public Entity {
 public:
  Writer(const Participant& participant, const Topic<T>& topic, const Qos& qos,
         const Listener* listener = nullptr)
      : Entity(Check(dds_create_writer(participant.handle(), topic.handle(), qos.get(),
                                       listener != nullptr ? listener->get() : nullptr),
                     "dds_create_writer")) {}

  /// DDS_RETCODE_OK, or Cyclone's error code (e.g. DDS_RETCODE_TIMEOUT when a reliable
  /// history stayed full for the QoS's max blocking time).
  dds_return_t Write(const T& sample) const { return dds_write(handle(), &sample); }

  /// Readers matched now.
  int MatchedReaders() const {
    dds_publication_matched_status_t status{};
    Check(dds_get_publication_matched_status(handle(), &status),
          "dds_get_publication_matched_status");
    return static_cast<int>(status.current_count);
  }
  /// Waits until at least `count` readers matched or `timeout` passed; returns whether they did.
  bool WaitForReaders(int count, std::chrono::nanoseconds timeout) const {
    return detail::WaitForMatch(handle(), DDS_PUBLICATION_MATCHED_STATUS, count, timeout,
                                [this] { return MatchedReaders(); });
  }
};

/// A reader of T.
template <typename T>
class Reader : public Entity {
 public:
  /// Most samples one TakeEach handles.
  static constexpr int kMaxTake = 32;

  Reader(const Participant& participant, const Topic<T>& topic, const Qos& qos,
         const Listener* listener = nullptr)
      : Entity(Check(dds_create_reader(participant.handle(), topic.handle(), qos.get(),
                                       listener != nullptr ? listener->get() : nullptr),
                     "dds_create_reader")) {}

  /// Takes up to `max` (<= kMaxTake) samples on loan and calls fn(const T&, const
  /// dds_sample_info_t&) for each one with valid data (not for disposals or unregistrations);
  /// the loan is returned even if fn throws. Returns the number of valid samples.
  template <typename Fn>
  int TakeEach(Fn&& fn, int max = kMaxTake) const {
    std::array<void*, kMaxTake> samples{};
    std::array<dds_sample_info_t, kMaxTake> infos{};
    const int wanted = max < kMaxTake ? max : kMaxTake;
    const dds_return_t taken =
        Check(dds_take(handle(), samples.data(), infos.data(), static_cast<std::size_t>(wanted),
                       static_cast<std::uint32_t>(wanted)),
              "dds_take");
    struct LoanGuard {
      dds_entity_t reader;
      void** buffers;
      dds_return_t count;
      ~LoanGuard() {
        if (count > 0) dds_return_loan(reader, buffers, count);
      }
    } guard{handle(), samples.data(), taken};
    int valid = 0;
    for (dds_return_t i = 0; i < taken; ++i) {
      if (!infos[static_cast<std::size_t>(i)].valid_data) continue;
      ++valid;
      fn(*static_cast<const T*>(samples[static_cast<std::size_t>(i)]),
         infos[static_cast<std::size_t>(i)]);
    }
    return valid;
  }

  /// Writers matched now.
  int MatchedWriters() const {
    dds_subscription_matched_status_t status{};
    Check(dds_get_subscription_matched_status(handle(), &status),
          "dds_get_subscription_matched_status");
    return static_cast<int>(status.current_count);
  }
  /// Waits until at least `count` writers matched or `timeout` passed; returns whether they did.
  bool WaitForWriters(int count, std::chrono::nanoseconds timeout) const {
    return detail::WaitForMatch(handle(), DDS_SUBSCRIPTION_MATCHED_STATUS, count, timeout,
                                [this] { return MatchedWriters(); });
  }
  /// The liveliness status now (and resets its change counts).
  dds_liveliness_changed_status_t LivelinessChanged() const {
    dds_liveliness_changed_status_t status{};
    Check(dds_get_liveliness_changed_status(handle(), &status),
          "dds_get_liveliness_changed_status");
    return status;
  }
};

/// Triggers when a reader holds samples in the given states (DDS_ANY_STATE: any sample).
class ReadCondition : public Entity {
 public:
  explicit ReadCondition(const Entity& reader, std::uint32_t mask = DDS_ANY_STATE);
};

/// A condition the application triggers itself (from any thread).
class GuardCondition : public Entity {
 public:
  explicit GuardCondition(const Participant& participant);
  void Trigger() const;
  /// Returns whether it was triggered, and clears it.
  bool Take() const;
};

/// Waits on attached conditions (read conditions, guard conditions, entities' statuses).
class WaitSet : public Entity {
 public:
  /// The id Wait reports after SetTrigger(true).
  static constexpr dds_attach_t kTriggerId = -1;

  explicit WaitSet(const Participant& participant);
  /// `entity` triggers the waitset; Wait reports it as `id`. The entity must outlive the
  /// attachment (Detach, or delete the waitset first).
  void Attach(const Entity& entity, dds_attach_t id) const;
  void Detach(const Entity& entity) const;
  /// Blocks until an attached entity triggers or `timeout` passes (negative: do not block);
  /// writes the ids of the triggered ones into `triggered` and returns how many (0: timeout).
  int Wait(std::chrono::nanoseconds timeout, std::span<dds_attach_t> triggered) const;
  /// Wakes a Wait on another thread, which reports kTriggerId (and every later Wait, until
  /// cleared with false).
  void SetTrigger(bool trigger) const;
};

}  // namespace surefoot::dds
