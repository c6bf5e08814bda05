#include "task/dds_io.hpp"

#include <cstdio>
#include <cstring>

namespace acs::task {

namespace {

dds_duration_t seconds_to_duration(double s) noexcept {
  return static_cast<dds_duration_t>(s * 1e9);
}

}  // namespace

void DdsIo::on_liveliness(dds_entity_t, const dds_liveliness_changed_status_t status, void* arg) {
  auto* self = static_cast<DdsIo*>(arg);
  self->alive_.store(status.alive_count);
}

bool DdsIo::open(Role role, std::uint32_t domain_id, const DdsConfig& cfg, char* err,
                 std::size_t err_size) noexcept {
  close();
  role_ = role;
  auto fail = [&](const char* what, dds_return_t rc) {
    std::snprintf(err, err_size, "DDS: %s failed: %s", what, dds_strretcode(rc));
    close();
    return false;
  };
  participant_ = dds_create_participant(domain_id, nullptr, nullptr);
  if (participant_ < 0) {
    const dds_return_t rc = participant_;
    participant_ = 0;
    return fail("create participant (check CYCLONEDDS_URI)", rc);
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

  const dds_entity_t t_sample =
      dds_create_topic(participant_, &acs_msg_SensorSample_desc, "acs_SensorSample", qos, nullptr);
  const dds_entity_t t_torque = dds_create_topic(participant_, &acs_msg_TorqueCommand_desc,
                                                 "acs_TorqueCommand", qos, nullptr);
  const dds_entity_t t_mode = dds_create_topic(participant_, &acs_msg_ModeCommand_desc,
                                               "acs_ModeCommand", qos_deep, nullptr);
  const dds_entity_t t_health = dds_create_topic(participant_, &acs_msg_ControllerHealth_desc,
                                                 "acs_ControllerHealth", qos_deep, nullptr);
  if (t_sample < 0 || t_torque < 0 || t_mode < 0 || t_health < 0) {
    dds_delete_qos(qos);
    dds_delete_qos(qos_deep);
    return fail("create topic",
                t_sample < 0 ? t_sample : (t_torque < 0 ? t_torque : (t_mode < 0 ? t_mode : t_health)));
  }
  // The listener is given at creation: Cyclone 0.10.2 does not fire pending events on a
  // later dds_set_listener.
  dds_listener_t* listener = dds_create_listener(this);
  dds_lset_liveliness_changed(listener, &DdsIo::on_liveliness);
  dds_entity_t primary = 0;
  if (role == Role::kController) {
    sample_reader_ = dds_create_reader(participant_, t_sample, qos, listener);
    mode_reader_ = dds_create_reader(participant_, t_mode, qos_deep, nullptr);
    torque_writer_ = dds_create_writer(participant_, t_torque, qos, nullptr);
    health_writer_ = dds_create_writer(participant_, t_health, qos_deep, nullptr);
    primary = sample_reader_;
  } else {
    torque_reader_ = dds_create_reader(participant_, t_torque, qos, listener);
    health_reader_ = dds_create_reader(participant_, t_health, qos_deep, nullptr);
    sample_writer_ = dds_create_writer(participant_, t_sample, qos, nullptr);
    mode_writer_ = dds_create_writer(participant_, t_mode, qos_deep, nullptr);
    primary = torque_reader_;
  }
  dds_delete_listener(listener);
  dds_delete_qos(qos);
  dds_delete_qos(qos_deep);
  const dds_entity_t ents[] = {sample_reader_, mode_reader_, torque_writer_, health_writer_,
                               torque_reader_, health_reader_, sample_writer_, mode_writer_};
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
  }
  return true;
}

void DdsIo::close() noexcept {
  if (participant_ > 0) {
    dds_delete(participant_);
  }
  participant_ = 0;
  sample_reader_ = sample_writer_ = torque_reader_ = torque_writer_ = 0;
  mode_reader_ = mode_writer_ = health_reader_ = health_writer_ = 0;
  waitset_ = primary_condition_ = command_condition_ = 0;
  alive_.store(0);
}

template <typename T>
int DdsIo::take(dds_entity_t reader, T* out, std::uint32_t max) noexcept {
  if (reader <= 0) {
    return -1;
  }
  if (max > kMaxTake) {
    max = kMaxTake;
  }
  for (std::uint32_t i = 0; i < max; ++i) {
    ptrs_[i] = &out[i];
  }
  const dds_return_t n = dds_take(reader, ptrs_, infos_, max, max);
  if (n < 0) {
    return -1;
  }
  // Compact: keep only valid data (a dispose or unregister carries none), oldest first.
  int valid = 0;
  for (int i = 0; i < n; ++i) {
    if (infos_[i].valid_data) {
      if (valid != i) {
        std::memcpy(&out[valid], &out[i], sizeof(T));
      }
      last_source_ns_ = infos_[i].source_timestamp;
      ++valid;
    }
  }
  return valid;
}

int DdsIo::take_samples(acs_msg_SensorSample* out, std::uint32_t max) noexcept {
  return take(sample_reader_, out, max);
}
int DdsIo::take_mode_commands(acs_msg_ModeCommand* out, std::uint32_t max) noexcept {
  return take(mode_reader_, out, max);
}
int DdsIo::take_torques(acs_msg_TorqueCommand* out, std::uint32_t max) noexcept {
  return take(torque_reader_, out, max);
}
int DdsIo::take_health(acs_msg_ControllerHealth* out, std::uint32_t max) noexcept {
  return take(health_reader_, out, max);
}
bool DdsIo::write_torque(const acs_msg_TorqueCommand& cmd) noexcept {
  return torque_writer_ > 0 && dds_write(torque_writer_, &cmd) == DDS_RETCODE_OK;
}
bool DdsIo::write_health(const acs_msg_ControllerHealth& h) noexcept {
  return health_writer_ > 0 && dds_write(health_writer_, &h) == DDS_RETCODE_OK;
}
bool DdsIo::write_sample(const acs_msg_SensorSample& s) noexcept {
  return sample_writer_ > 0 && dds_write(sample_writer_, &s) == DDS_RETCODE_OK;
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
  const dds_entity_t w = role_ == Role::kController ? torque_writer_ : sample_writer_;
  dds_publication_matched_status_t st;
  if (w <= 0 || dds_get_publication_matched_status(w, &st) != DDS_RETCODE_OK) {
    return 0;
  }
  return st.current_count;
}

}  // namespace acs::task

namespace acs::task {

std::uint32_t DdsIo::input_matched() const noexcept {
  const dds_entity_t r = role_ == Role::kController ? sample_reader_ : torque_reader_;
  dds_subscription_matched_status_t st;
  if (r <= 0 || dds_get_subscription_matched_status(r, &st) != DDS_RETCODE_OK) {
    return 0;
  }
  return st.current_count;
}

}  // namespace acs::task
