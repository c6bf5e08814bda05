#include "acs/task/dds_bus.hpp"

#include <algorithm>

#include "acs/task/idl_convert.hpp"

namespace acs::task {

bool DdsBus::start(DdsIo& io) noexcept {
  io_ = &io;
  return health_pub_.start(io);  // the telemetry thread is created here, at init
}

int DdsBus::take_samples(ReceivedSample* out, std::uint32_t max) noexcept {
  const std::uint32_t m = max < Bus::kMaxTake ? max : Bus::kMaxTake;
  const int n = io_->take_samples(samples_, m, info_);
  for (int i = 0; i < n; ++i) {
    out[i].msg = from_idl(samples_[i]);
    out[i].writer = info_[i].writer;
    out[i].source_time_ns = info_[i].source_time_ns;
    out[i].reception_time_ns = info_[i].reception_time_ns;
  }
  return n;
}

int DdsBus::take_commands(ReceivedCommand* out, std::uint32_t max) noexcept {
  const std::uint32_t m = max < Bus::kMaxTake ? max : Bus::kMaxTake;
  const int n = io_->take_mode_commands(commands_, m, info_);
  for (int i = 0; i < n; ++i) {
    out[i].msg = from_idl(commands_[i]);
    out[i].writer = info_[i].writer;
    out[i].source_time_ns = info_[i].source_time_ns;
    out[i].reception_time_ns = info_[i].reception_time_ns;
  }
  return n;
}

bool DdsBus::write_torque(const TorqueCommandMsg& cmd) noexcept {
  return io_->write_torque(to_idl(cmd));
}

bool DdsBus::write_health(const ControllerHealthMsg& h) noexcept {
  health_pub_.submit(to_idl(h));
  return true;
}

bool DdsBus::wait_for_data(std::int64_t timeout_ns) noexcept { return io_->wait_for_data(timeout_ns); }

bool DdsBus::writer_alive(WriterId w) noexcept {
  return io_->writer_matched(DdsIo::WriterKind::kSample, w);
}

std::int64_t DdsBus::wall_time_ns() noexcept { return dds_time(); }

std::uint32_t DdsBus::sample_writers_alive() noexcept { return io_->peers_alive(); }

// Counted only as far as the health writer matches as many readers too: the health that
// announces a new reader must reach it (matching is per endpoint, and either may come first).
std::uint32_t DdsBus::torque_readers_matched() noexcept {
  return std::min(io_->output_matched(), io_->health_matched());
}

// ModeCommands and SensorSamples that the secure profile's pins refused.
std::uint64_t DdsBus::refused_by_pin() noexcept {
  return io_->refused_samples() + io_->sample_refused_samples();
}

}  // namespace acs::task
