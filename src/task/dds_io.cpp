// SPDX-License-Identifier: Apache-2.0
#include "acs/task/dds_io.hpp"

#include "acs/task/log.hpp"

#include <cstdio>
#include <cstring>

#include "dds/ddsi/ddsi_serdata.h"

namespace acs::task {

namespace {

dds_duration_t seconds_to_duration(double s) noexcept {
  return static_cast<dds_duration_t>(s * 1e9);
}

const char* role_name(DdsIo::Role r) noexcept {
  switch (r) {
    case DdsIo::Role::kController: return "controller";
    case DdsIo::Role::kPlant: return "plant";
    case DdsIo::Role::kOperator: return "operator";
  }
  return "?";
}

}  // namespace

// The dds.sec.* participant properties of one identity (the three standard plugins of
// Cyclone DDS 0.10.2; the bare library names load without paths).
void set_security_qos(dds_qos_t* qos, const SecurityProfile& p) noexcept {
  char uri[SecurityProfile::kPathCapacity + 8];
  auto file = [&uri](const char* path) {
    std::snprintf(uri, sizeof uri, "file:%s", path);
    return uri;
  };
  dds_qset_prop(qos, "dds.sec.auth.library.path", "dds_security_auth");
  dds_qset_prop(qos, "dds.sec.auth.library.init", "init_authentication");
  dds_qset_prop(qos, "dds.sec.auth.library.finalize", "finalize_authentication");
  dds_qset_prop(qos, "dds.sec.access.library.path", "dds_security_ac");
  dds_qset_prop(qos, "dds.sec.access.library.init", "init_access_control");
  dds_qset_prop(qos, "dds.sec.access.library.finalize", "finalize_access_control");
  dds_qset_prop(qos, "dds.sec.crypto.library.path", "dds_security_crypto");
  dds_qset_prop(qos, "dds.sec.crypto.library.init", "init_crypto");
  dds_qset_prop(qos, "dds.sec.crypto.library.finalize", "finalize_crypto");
  dds_qset_prop(qos, "dds.sec.auth.identity_ca", file(p.identity_ca));
  dds_qset_prop(qos, "dds.sec.auth.identity_certificate", file(p.identity_cert));
  dds_qset_prop(qos, "dds.sec.auth.private_key", file(p.private_key));
  dds_qset_prop(qos, "dds.sec.access.permissions_ca", file(p.permissions_ca));
  dds_qset_prop(qos, "dds.sec.access.governance", file(p.governance));
  dds_qset_prop(qos, "dds.sec.access.permissions", file(p.permissions));
}

void DdsIo::on_liveliness(dds_entity_t, const dds_liveliness_changed_status_t status, void* arg) {
  auto* self = static_cast<DdsIo*>(arg);
  self->alive_.store(status.alive_count);
}

void DdsIo::Pin::reset() noexcept {
  enabled = false;
  reader = 0;
  topic = "";
  pending.store(false);
  refused_samples.store(0);
  refused_writers.store(0);
  allowed_writers.store(0);
  for (std::uint32_t i = 0; i < kMaxPinnedWriters; ++i) {
    handles[i].store(0);
    verdicts[i].store(kUnknown);
  }
}

DdsIo::Pin* DdsIo::pin_of(dds_entity_t reader) noexcept {
  for (Pin& p : pins_) {
    if (p.enabled && p.reader == reader) {
      return &p;
    }
  }
  return nullptr;
}

void DdsIo::on_pinned_matched(dds_entity_t reader, const dds_subscription_matched_status_t status,
                              void* arg) {
  auto* self = static_cast<DdsIo*>(arg);
  Pin* pin = self->pin_of(reader);
  if (pin != nullptr && status.current_count_change > 0 && status.last_publication_handle != 0 &&
      classify(*pin, status.last_publication_handle) == kUnknown) {
    pin->pending.store(true);  // classified later by the taking thread
  }
}

// On Cyclone's receive thread, before the sample enters the history: cached verdicts only.
bool DdsIo::pin_filter(const dds_sample_info_t* info, void* arg) {
  auto* pin = static_cast<Pin*>(arg);
  const dds_instance_handle_t writer = info->publication_handle;
  for (std::uint32_t i = 0; i < kMaxPinnedWriters; ++i) {
    if (pin->handles[i].load(std::memory_order_acquire) == writer) {
      const std::uint8_t v = pin->verdicts[i].load(std::memory_order_acquire);
      if (v == kAllowed) {
        return true;
      }
      if (v == kRefused) {
        pin->refused_samples.fetch_add(1, std::memory_order_relaxed);
        return false;
      }
    }
  }
  pin->pending.store(true);  // not classified yet: refused (fail closed), counted
  pin->refused_samples.fetch_add(1, std::memory_order_relaxed);
  return false;
}

void DdsIo::resolve(Pin& pin) noexcept {
  if (!pin.enabled || pin.reader <= 0 || !pin.pending.load(std::memory_order_relaxed) ||
      !pin.pending.exchange(false)) {
    return;
  }
  dds_instance_handle_t handles[kMaxPinnedWriters];
  const dds_return_t n = dds_get_matched_publications(pin.reader, handles, kMaxPinnedWriters);
  for (dds_return_t i = 0; i < n && i < static_cast<dds_return_t>(kMaxPinnedWriters); ++i) {
    if (classify(pin, handles[i]) == kUnknown) {
      pin.pending.store(true);
    }
  }
}

void DdsIo::resolve_pins() noexcept {
  for (Pin& p : pins_) {
    resolve(p);
  }
}

std::uint8_t DdsIo::classify(Pin& pin, dds_instance_handle_t writer) noexcept {
  std::uint32_t free_slot = kMaxPinnedWriters;
  for (std::uint32_t i = 0; i < kMaxPinnedWriters; ++i) {
    const dds_instance_handle_t h = pin.handles[i].load(std::memory_order_acquire);
    if (h == writer) {
      const std::uint8_t v = pin.verdicts[i].load(std::memory_order_acquire);
      if (v != kUnknown) {
        return v;
      }
    } else if (h == 0 && free_slot == kMaxPinnedWriters) {
      free_slot = i;
    }
  }
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(pin.reader, writer);
  if (ep == nullptr) {
    return kUnknown;  // not (or no longer) matched: refused by the caller, not cached
  }
  const bool allowed = std::memcmp(ep->key.v, pin.prefix, sizeof pin.prefix) == 0;
  char got[33];
  for (int i = 0; i < 16; ++i) {
    std::snprintf(got + 2 * i, 3, "%02x", ep->key.v[i]);
  }
  dds_builtintopic_free_endpoint(ep);
  const std::uint8_t verdict = allowed ? kAllowed : kRefused;
  // Cache it (two threads may classify the same writer at once: both reach the same verdict).
  bool counted = false;
  for (std::uint32_t i = free_slot; i < kMaxPinnedWriters && !counted; ++i) {
    dds_instance_handle_t expected = 0;
    if (pin.handles[i].compare_exchange_strong(expected, writer, std::memory_order_acq_rel)) {
      pin.verdicts[i].store(verdict, std::memory_order_release);
      counted = true;
    } else if (expected == writer) {
      return verdict;  // the other thread cached (and reported) it
    }
  }
  if (allowed) {
    pin.allowed_writers.fetch_add(1);
  } else {
    pin.refused_writers.fetch_add(1);
    char want[13];
    format_prefix(pin.prefix, want);
    log_line(Severity::kWarning,
             "DDS Security: %s: refused writer %s (participant GUID prefix %.12s...): not the "
             "pinned %s (%s...); its samples are counted and dropped",
             pin.topic, got, got, pin.label, want);
  }
  return verdict;
}

bool DdsIo::open(Role role, std::uint32_t domain_id, const DdsConfig& cfg, char* err,
                 std::size_t err_size, const SecurityProfile* security) noexcept {
  close();
  role_ = role;
  secure_ = security != nullptr && security->enabled;
  for (Pin& p : pins_) {
    p.reset();
    p.io = this;
  }
  Pin& cmd_pin = pins_[kCommandPin];
  cmd_pin.enabled = secure_ && security->pin_enabled && role != Role::kOperator;
  if (cmd_pin.enabled) {
    std::memcpy(cmd_pin.prefix, security->pin_prefix, sizeof cmd_pin.prefix);
    std::snprintf(cmd_pin.label, sizeof cmd_pin.label, "%s", security->pin_label);
    cmd_pin.topic = role == Role::kPlant ? "acs_TorqueCommand" : "acs_ModeCommand";
  }
  Pin& sample_pin = pins_[kSamplePin];
  sample_pin.enabled = secure_ && security->sample_pin_enabled && role == Role::kController;
  if (sample_pin.enabled) {
    std::memcpy(sample_pin.prefix, security->sample_pin_prefix, sizeof sample_pin.prefix);
    std::snprintf(sample_pin.label, sizeof sample_pin.label, "%s", security->sample_pin_label);
    sample_pin.topic = "acs_SensorSample";
  }
  auto fail = [&](const char* what, dds_return_t rc) {
    std::snprintf(err, err_size, "DDS: %s failed: %s", what, dds_strretcode(rc));
    close();
    return false;
  };
  dds_qos_t* pqos = nullptr;
  if (secure_) {
    pqos = dds_create_qos();
    set_security_qos(pqos, *security);
  }
  participant_ = dds_create_participant(domain_id, pqos, nullptr);
  if (pqos != nullptr) {
    dds_delete_qos(pqos);
  }
  if (participant_ < 0) {
    const dds_return_t rc = participant_;
    participant_ = 0;
    return fail(secure_ ? "create secure participant (Cyclone's reason is on stderr above)"
                        : "create participant (check CYCLONEDDS_URI)",
                rc);
  }
  if (secure_) {
    // Security in effect? The GUID prefix of an authenticated participant is derived from its
    // certificate; a participant without security gets an unrelated one.
    dds_guid_t g;
    if (dds_get_guid(participant_, &g) != DDS_RETCODE_OK ||
        std::memcmp(g.v, security->own_prefix, sizeof security->own_prefix) != 0) {
      char want[13];
      char got[13];
      format_prefix(security->own_prefix, want);
      format_prefix(g.v, got);
      std::snprintf(err, err_size,
                    "DDS Security is not in effect for the %s participant: GUID prefix %s..., "
                    "expected %s... from %s",
                    role_name(role), got, want, security->identity_cert);
      close();
      return false;
    }
  }
  // Explicit QoS, the same on both sides of every topic.
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos,
                       cfg.reliability == Reliability::kReliable ? DDS_RELIABILITY_RELIABLE
                                                                 : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, static_cast<int32_t>(cfg.history_depth));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_deadline(qos, seconds_to_duration(cfg.deadline_s));
  dds_qset_liveliness(qos, DDS_LIVELINESS_AUTOMATIC, seconds_to_duration(cfg.liveliness_lease_s));
  // Health and commands keep a few samples so that none is overwritten between takes.
  dds_qos_t* qos_deep = dds_create_qos();
  dds_copy_qos(qos_deep, qos);
  dds_qset_history(qos_deep, DDS_HISTORY_KEEP_LAST, 8);
  // [dds] shared_memory: Cyclone hands a topic to iceoryx only with an infinite deadline (and
  // KEEP_LAST, VOLATILE or TRANSIENT_LOCAL, automatic liveliness, one plain partition). Only
  // the samples and torques (`qos`) lose theirs: commands, health and events keep the
  // configured QoS and stay on the network, so a console matches whatever the task's setting.
  if (cfg.shared_memory) {
    dds_qset_deadline(qos, DDS_INFINITY);
  }
  // Health: TRANSIENT_LOCAL, so a reader that joins late (a console, a restarted simulator)
  // gets the newest snapshot at once; the writer keeps that one only (depth 1), readers 8.
  dds_qos_t* qos_health_w = dds_create_qos();
  dds_copy_qos(qos_health_w, qos_deep);
  dds_qset_durability(qos_health_w, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos_health_w, DDS_HISTORY_KEEP_LAST, 1);
  dds_qos_t* qos_health_r = dds_create_qos();
  dds_copy_qos(qos_health_r, qos_deep);
  dds_qset_durability(qos_health_r, DDS_DURABILITY_TRANSIENT_LOCAL);
  // Events: reliable whatever the sample topics use (every event matters), TRANSIENT_LOCAL
  // with the newest kEventHistory kept for late joiners; sporadic, so no deadline.
  dds_qos_t* qos_event_w = dds_create_qos();
  dds_copy_qos(qos_event_w, qos);
  dds_qset_reliability(qos_event_w, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(qos_event_w, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos_event_w, DDS_HISTORY_KEEP_LAST, static_cast<int32_t>(kEventHistory));
  // What a TRANSIENT_LOCAL writer keeps for late joiners is its durability-service history
  // (Cyclone's default: the last one).
  dds_qset_durability_service(qos_event_w, 0, DDS_HISTORY_KEEP_LAST,
                              static_cast<int32_t>(kEventHistory), DDS_LENGTH_UNLIMITED,
                              DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  dds_qset_deadline(qos_event_w, DDS_INFINITY);
  dds_qos_t* qos_event_r = dds_create_qos();
  dds_copy_qos(qos_event_r, qos_event_w);
  dds_qset_history(qos_event_r, DDS_HISTORY_KEEP_LAST, static_cast<int32_t>(2 * kEventHistory));
  dds_qos_t* owned_qos[] = {qos, qos_deep, qos_health_w, qos_health_r, qos_event_w, qos_event_r};
  auto delete_qos = [&owned_qos]() {
    for (dds_qos_t*& q : owned_qos) {
      if (q != nullptr) {
        dds_delete_qos(q);
        q = nullptr;
      }
    }
  };

  // Only the topics this role uses: on the secure bus a topic needs a permission.
  const bool use_sample = role != Role::kOperator;
  const bool use_torque = role != Role::kOperator;
  const bool use_mode = role != Role::kPlant || !secure_;
  const bool use_health = true;
  const bool use_event = role != Role::kPlant;
  struct TopicSpec {
    bool used;
    const dds_topic_descriptor_t* desc;
    const char* name;
    const dds_qos_t* q;
    dds_entity_t topic;
  };
  TopicSpec topics[] = {
      {use_sample, &acs_msg_SensorSample_desc, "acs_SensorSample", qos, 0},
      {use_torque, &acs_msg_TorqueCommand_desc, "acs_TorqueCommand", qos, 0},
      {use_mode, &acs_msg_ModeCommand_desc, "acs_ModeCommand", qos_deep, 0},
      {use_health, &acs_msg_ControllerHealth_desc, "acs_ControllerHealth", qos_health_w, 0},
      {use_event, &acs_msg_Event_desc, "acs_Event", qos_event_w, 0},
  };
  for (TopicSpec& t : topics) {
    if (!t.used) {
      continue;
    }
    t.topic = dds_create_topic(participant_, t.desc, t.name, t.q, nullptr);
    Pin* topic_pin = nullptr;
    for (Pin& p : pins_) {
      if (p.enabled && std::strcmp(t.name, p.topic) == 0) {
        topic_pin = &p;
      }
    }
    if (t.topic > 0 && topic_pin != nullptr) {
      // The pin, before the reader exists (the filter applies to this topic entity's readers).
      dds_topic_filter filter{};
      filter.mode = DDS_TOPIC_FILTER_SAMPLEINFO_ARG;
      filter.f.sampleinfo_arg = &DdsIo::pin_filter;
      filter.arg = topic_pin;
      const dds_return_t frc = dds_set_topic_filter_extended(t.topic, &filter);
      if (frc < 0) {
        delete_qos();
        return fail("set the writer pin (topic filter)", frc);
      }
    }
    if (t.topic < 0) {
      delete_qos();
      char what[128];
      std::snprintf(what, sizeof what, "create topic %s (%s participant)", t.name, role_name(role));
      return fail(what, t.topic);
    }
  }
  const dds_entity_t t_sample = topics[0].topic;
  const dds_entity_t t_torque = topics[1].topic;
  const dds_entity_t t_mode = topics[2].topic;
  const dds_entity_t t_health = topics[3].topic;
  const dds_entity_t t_event = topics[4].topic;
  // Listeners are given at creation: Cyclone 0.10.2 does not fire pending events on a
  // later dds_set_listener.
  dds_listener_t* listener = dds_create_listener(this);
  dds_lset_liveliness_changed(listener, &DdsIo::on_liveliness);
  // The pinned readers' listener: matched writers are classified at first contact (and, for
  // a pinned primary input, liveliness as on the plain bus). One listener, this DdsIo as its
  // argument: the callback finds the pin by its reader.
  dds_listener_t* pinned_listener = dds_create_listener(this);
  dds_lset_subscription_matched(pinned_listener, &DdsIo::on_pinned_matched);
  dds_lset_liveliness_changed(pinned_listener, &DdsIo::on_liveliness);
  dds_listener_t* pinned_command_listener = dds_create_listener(this);
  dds_lset_subscription_matched(pinned_command_listener, &DdsIo::on_pinned_matched);
  const bool cmd_pinned = pins_[kCommandPin].enabled;
  const bool sample_pinned = pins_[kSamplePin].enabled;
  dds_entity_t primary = 0;
  if (role == Role::kController) {
    sample_reader_ = dds_create_reader(participant_, t_sample, qos,
                                       sample_pinned ? pinned_listener : listener);
    pins_[kSamplePin].reader = sample_pinned ? sample_reader_ : 0;
    mode_reader_ = dds_create_reader(participant_, t_mode, qos_deep,
                                     cmd_pinned ? pinned_command_listener : nullptr);
    torque_writer_ = dds_create_writer(participant_, t_torque, qos, nullptr);
    health_writer_ = dds_create_writer(participant_, t_health, qos_health_w, nullptr);
    event_writer_ = dds_create_writer(participant_, t_event, qos_event_w, nullptr);
    primary = sample_reader_;
    pins_[kCommandPin].reader = cmd_pinned ? mode_reader_ : 0;
  } else if (role == Role::kPlant) {
    torque_reader_ = dds_create_reader(participant_, t_torque, qos,
                                       cmd_pinned ? pinned_listener : listener);
    health_reader_ = dds_create_reader(participant_, t_health, qos_health_r, nullptr);
    sample_writer_ = dds_create_writer(participant_, t_sample, qos, nullptr);
    if (use_mode) {
      mode_writer_ = dds_create_writer(participant_, t_mode, qos_deep, nullptr);
    }
    primary = torque_reader_;
    pins_[kCommandPin].reader = cmd_pinned ? torque_reader_ : 0;
  } else {
    health_reader_ = dds_create_reader(participant_, t_health, qos_health_r, nullptr);
    event_reader_ = dds_create_reader(participant_, t_event, qos_event_r, nullptr);
    mode_writer_ = dds_create_writer(participant_, t_mode, qos_deep, nullptr);
    primary = health_reader_;
  }
  dds_delete_listener(listener);
  dds_delete_listener(pinned_listener);
  dds_delete_listener(pinned_command_listener);
  delete_qos();
  const dds_entity_t ents[] = {sample_reader_, mode_reader_,  torque_writer_, health_writer_,
                               torque_reader_, health_reader_, sample_writer_, mode_writer_,
                               event_writer_,  event_reader_};
  for (dds_entity_t e : ents) {
    if (e < 0) {
      return fail("create reader/writer", e);
    }
  }
  waitset_ = dds_create_waitset(participant_);
  primary_condition_ = dds_create_readcondition(primary, DDS_ANY_STATE);
  if (waitset_ < 0 || primary_condition_ < 0) {
    return fail("create waitset", waitset_ < 0 ? waitset_ : primary_condition_);
  }
  dds_return_t rc = dds_waitset_attach(waitset_, primary_condition_, primary);
  if (rc < 0) {
    return fail("attach waitset", rc);
  }
  if (role == Role::kController) {
    // Commands wake the task too, so that one sent before a sample is handled before it.
    command_condition_ = dds_create_readcondition(mode_reader_, DDS_ANY_STATE);
    rc = command_condition_ < 0 ? command_condition_
                                : dds_waitset_attach(waitset_, command_condition_, mode_reader_);
    if (rc < 0) {
      return fail("attach waitset", rc);
    }
  } else if (role == Role::kOperator) {
    // Events wake the operator too (a console waits for its command's acknowledgement).
    command_condition_ = dds_create_readcondition(event_reader_, DDS_ANY_STATE);
    rc = command_condition_ < 0 ? command_condition_
                                : dds_waitset_attach(waitset_, command_condition_, event_reader_);
    if (rc < 0) {
      return fail("attach waitset", rc);
    }
  }
  return true;
}

void DdsIo::close() noexcept {
  if (participant_ > 0) {
    dds_delete(participant_);
  }
  participant_ = 0;
  sample_reader_ = sample_writer_ = second_sample_writer_ = torque_reader_ = torque_writer_ = 0;
  second_torque_writer_ = 0;
  mode_reader_ = mode_writer_ = health_reader_ = health_writer_ = 0;
  event_reader_ = event_writer_ = 0;
  waitset_ = primary_condition_ = command_condition_ = 0;
  for (Pin& p : pins_) {
    p.reader = 0;
    p.pending.store(false);
  }
  alive_.store(0);
}

void DdsIo::release(Refs& r) noexcept {
  for (std::uint32_t i = 0; i < r.n && i < kMaxTake; ++i) {
    if (r.d[i] != nullptr) {
      ddsi_serdata_unref(r.d[i]);
      r.d[i] = nullptr;
    }
  }
  r.n = 0;
}

bool DdsIo::pins_pending() const noexcept {
  for (const Pin& p : pins_) {
    if (p.enabled && p.pending.load(std::memory_order_relaxed)) {
      return true;
    }
  }
  return false;
}

template <typename T>
int DdsIo::take(dds_entity_t reader, T* out, std::uint32_t max, TakeInfo* info,
                Refs* refs) noexcept {
  if (refs != nullptr) {
    refs->n = 0;
  }
  if (reader <= 0) {
    return -1;
  }
  if (max > kMaxTake) {
    max = kMaxTake;
  }
  dds_return_t n = 0;
  if (refs == nullptr) {
    for (std::uint32_t i = 0; i < max; ++i) {
      ptrs_[i] = &out[i];
    }
    n = dds_take(reader, ptrs_, infos_, max, max);
  } else {
    // By reference: the reader's history hands its reference to each serdata over to refs
    // (nothing is freed here); the data are deserialized into out below.
    n = dds_takecdr(reader, refs->d, max, infos_, DDS_ANY_STATE);
    refs->n = n > 0 ? static_cast<std::uint32_t>(n) : 0;
  }
  if (n < 0) {
    return -1;
  }
  if (refs == nullptr) {
    if (Pin* pin = pin_of(reader)) {
      resolve(*pin);  // only when a writer is waiting for its verdict
    }
  }
  const std::int64_t now = info != nullptr ? dds_time() : 0;
  // Compact: keep only valid data (a dispose or unregister carries none), oldest first.
  // (Samples of the pinned input have passed the pin's filter on their way in.)
  int valid = 0;
  for (int i = 0; i < n; ++i) {
    if (!infos_[i].valid_data) {
      continue;
    }
    if (refs != nullptr) {
      // Fixed-size @final types: deserialization writes into out only, allocates nothing.
      if (!ddsi_serdata_to_sample(refs->d[i], &out[valid], nullptr, nullptr)) {
        continue;  // not decodable (cannot happen for a matched type): dropped
      }
    } else if (valid != i) {
      std::memcpy(&out[valid], &out[i], sizeof(T));
    }
    last_source_ns_ = infos_[i].source_timestamp;
    if (info != nullptr) {
      info[valid].writer = infos_[i].publication_handle;
      info[valid].source_time_ns = infos_[i].source_timestamp;
      info[valid].reception_time_ns = now;
    }
    ++valid;
  }
  return valid;
}

int DdsIo::take_samples(acs_msg_SensorSample* out, std::uint32_t max, TakeInfo* info,
                        Refs* refs) noexcept {
  return take(sample_reader_, out, max, info, refs);
}
int DdsIo::take_mode_commands(acs_msg_ModeCommand* out, std::uint32_t max, TakeInfo* info,
                              Refs* refs) noexcept {
  return take(mode_reader_, out, max, info, refs);
}
int DdsIo::take_torques(acs_msg_TorqueCommand* out, std::uint32_t max, TakeInfo* info) noexcept {
  return take(torque_reader_, out, max, info, nullptr);
}
int DdsIo::take_health(acs_msg_ControllerHealth* out, std::uint32_t max, TakeInfo* info) noexcept {
  return take(health_reader_, out, max, info, nullptr);
}
bool DdsIo::writer_matched(WriterKind kind, std::uint64_t writer) noexcept {
  const dds_entity_t r = kind == WriterKind::kSample   ? sample_reader_
                         : kind == WriterKind::kTorque ? torque_reader_
                         : kind == WriterKind::kMode   ? mode_reader_
                                                       : health_reader_;
  if (r <= 0) {
    return false;
  }
  dds_instance_handle_t handles[kMaxMatched];
  const dds_return_t n = dds_get_matched_publications(r, handles, kMaxMatched);
  if (n < 0) {
    return false;
  }
  const std::size_t listed = static_cast<std::size_t>(n) < kMaxMatched ? static_cast<std::size_t>(n) : kMaxMatched;
  for (std::size_t i = 0; i < listed; ++i) {
    if (handles[i] == writer) {
      return true;
    }
  }
  return false;
}
bool DdsIo::write_torque(const acs_msg_TorqueCommand& cmd) noexcept {
  return torque_writer_ > 0 && dds_write(torque_writer_, &cmd) == DDS_RETCODE_OK;
}
bool DdsIo::write_health(const acs_msg_ControllerHealth& h) noexcept {
  return health_writer_ > 0 && dds_write(health_writer_, &h) == DDS_RETCODE_OK;
}
bool DdsIo::write_event(const acs_msg_Event& e) noexcept {
  return event_writer_ > 0 && dds_write(event_writer_, &e) == DDS_RETCODE_OK;
}
int DdsIo::take_events(acs_msg_Event* out, std::uint32_t max, TakeInfo* info) noexcept {
  return take(event_reader_, out, max, info, nullptr);
}
bool DdsIo::write_sample(const acs_msg_SensorSample& s) noexcept {
  return sample_writer_ > 0 && dds_write(sample_writer_, &s) == DDS_RETCODE_OK;
}
namespace {
// The readers a writer has matched (its own side of discovery); 0 for no writer or an error.
std::uint32_t readers_matched(dds_entity_t writer) noexcept {
  dds_publication_matched_status_t st;
  if (writer <= 0 || dds_get_publication_matched_status(writer, &st) != DDS_RETCODE_OK) {
    return 0;
  }
  return st.current_count;
}

// A writer on `like`'s topic with `like`'s QoS (init time: allocates); 0 on failure.
dds_entity_t writer_like(dds_entity_t participant, dds_entity_t like) noexcept {
  dds_qos_t* q = dds_create_qos();
  dds_entity_t w = 0;
  if (dds_get_qos(like, q) == DDS_RETCODE_OK) {
    w = dds_create_writer(participant, dds_get_topic(like), q, nullptr);
  }
  dds_delete_qos(q);
  return w > 0 ? w : 0;
}
}  // namespace

bool DdsIo::open_second_sample_writer() noexcept {
  if (second_sample_writer_ <= 0 && sample_writer_ > 0) {
    second_sample_writer_ = writer_like(participant_, sample_writer_);
  }
  return second_sample_writer_ > 0;
}
bool DdsIo::open_second_torque_writer() noexcept {
  if (second_torque_writer_ <= 0 && torque_reader_ > 0 && !secure_) {
    // The reader's QoS: what it requests, a writer offers.
    second_torque_writer_ = writer_like(participant_, torque_reader_);
  }
  return second_torque_writer_ > 0;
}
std::uint32_t DdsIo::second_sample_writer_matched() const noexcept {
  return readers_matched(second_sample_writer_);
}
bool DdsIo::write_sample_second_writer(const acs_msg_SensorSample& s) noexcept {
  return second_sample_writer_ > 0 && dds_write(second_sample_writer_, &s) == DDS_RETCODE_OK;
}
bool DdsIo::write_torque_second_writer(const acs_msg_TorqueCommand& c) noexcept {
  return second_torque_writer_ > 0 && dds_write(second_torque_writer_, &c) == DDS_RETCODE_OK;
}
bool DdsIo::write_mode_command(const acs_msg_ModeCommand& c) noexcept {
  return mode_writer_ > 0 && dds_write(mode_writer_, &c) == DDS_RETCODE_OK;
}

bool DdsIo::wait_for_data(std::int64_t timeout_ns) noexcept {
  if (waitset_ <= 0) {
    return false;
  }
  dds_attach_t triggered[1];
  return dds_waitset_wait(waitset_, triggered, 1, timeout_ns) > 0;
}

std::uint32_t DdsIo::output_matched() const noexcept {
  const dds_entity_t w = role_ == Role::kController ? torque_writer_
                         : role_ == Role::kPlant    ? sample_writer_
                                                    : mode_writer_;
  return readers_matched(w);
}

std::uint32_t DdsIo::health_matched() const noexcept { return readers_matched(health_writer_); }

dds_entity_t DdsIo::primary_reader() const noexcept {
  return role_ == Role::kController ? sample_reader_
         : role_ == Role::kPlant    ? torque_reader_
                                    : health_reader_;
}

std::uint32_t DdsIo::input_matched() const noexcept {
  const dds_entity_t r = primary_reader();
  dds_subscription_matched_status_t st;
  if (r <= 0 || dds_get_subscription_matched_status(r, &st) != DDS_RETCODE_OK) {
    return 0;
  }
  return st.current_count;
}

std::uint32_t DdsIo::input_incompatible(std::uint32_t& last_policy_id) const noexcept {
  const dds_entity_t r = primary_reader();
  dds_requested_incompatible_qos_status_t st;
  if (r <= 0 || dds_get_requested_incompatible_qos_status(r, &st) != DDS_RETCODE_OK) {
    return 0;
  }
  last_policy_id = st.last_policy_id;
  return st.total_count;
}

}  // namespace acs::task
