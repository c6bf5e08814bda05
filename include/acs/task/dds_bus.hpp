// The bus seam over Cyclone DDS (the controller role of DdsIo): what acs_task runs on.
// Takes convert the IDL types to the bus messages (idl_convert) and give each sample its
// writer (publication handle), source timestamp and reception time. Health snapshots go to
// the telemetry thread (HealthPublisher), so the control thread never waits on, or
// allocates in, the serializer.
#pragma once

#include "acs/task/bus.hpp"
#include "acs/task/dds_io.hpp"
#include "acs/task/health_publisher.hpp"

namespace acs::task {

class DdsBus final : public Bus {
 public:
  // io must be open in the controller role. Starts the telemetry thread (init time).
  bool start(DdsIo& io) noexcept;
  // Stops the telemetry thread after it has written what is pending.
  void stop() noexcept { health_pub_.stop(); }

  int take_samples(ReceivedSample* out, std::uint32_t max) noexcept override;
  int take_commands(ReceivedCommand* out, std::uint32_t max) noexcept override;
  bool write_torque(const TorqueCommandMsg& cmd) noexcept override;
  bool write_health(const ControllerHealthMsg& h) noexcept override;
  bool wait_for_data(std::int64_t timeout_ns) noexcept override;
  bool writer_alive(WriterId w) noexcept override;
  std::int64_t wall_time_ns() noexcept override;
  std::uint32_t sample_writers_alive() noexcept override;
  std::uint64_t refused_by_pin() noexcept override;
  std::uint32_t torque_readers_matched() noexcept override;

 private:
  DdsIo* io_ = nullptr;
  HealthPublisher health_pub_{};
  acs_msg_SensorSample samples_[Bus::kMaxTake] = {};
  acs_msg_ModeCommand commands_[Bus::kMaxTake] = {};
  DdsIo::TakeInfo info_[Bus::kMaxTake] = {};
};

}  // namespace acs::task
