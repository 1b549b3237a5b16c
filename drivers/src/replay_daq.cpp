#include "suspd/drivers/replay_daq.hpp"

#include <cmath>
#include <utility>

namespace suspd::drivers {

ReplayDaq::ReplayDaq(ReplayDaqConfig cfg, std::unique_ptr<ReplaySource> source)
    : cfg_(std::move(cfg)), source_(std::move(source)) {
    if (!source_) throw DaqError("replay: no source of recorded frames");
    if (!(std::isfinite(cfg_.control_rate_hz) && cfg_.control_rate_hz > 0.0))
        throw DaqError("replay: the control rate must be a positive number of Hz");
    if (cfg_.dac_bits < 0 || cfg_.dac_bits > 32 || !(cfg_.dac_vmax > cfg_.dac_vmin))
        throw DaqError("replay: the recorded DAC needs 0..32 bits over a non-empty range");
    if (cfg_.slots.count < 0 || cfg_.slots.count > RawInputs::kMaxAi)
        throw DaqError("replay: the recorded AI layout has " + std::to_string(cfg_.slots.count) +
                       " slots; at most " + std::to_string(RawInputs::kMaxAi) + " are possible");
    if (cfg_.dac_bits > 0) dac_.emplace(cfg_.dac_bits, cfg_.dac_vmin, cfg_.dac_vmax);
}

void ReplayDaq::open(const ChannelMap& map) {
    if (const std::string why = check_channel_map(map); !why.empty()) throw DaqError("replay: " + why);
    source_->rewind();
    valve_stage_ = ValveStage(map.valve, cfg_.control_rate_hz);
    frame_ = ReplayFrame{};
    write_pending_fail_ = false;
    underruns_ = frames_ = 0;
    open_ = true;
    (void)safe();
}

void ReplayDaq::close() noexcept {
    if (!open_) return;
    (void)safe();
    open_ = false;
}

Status ReplayDaq::read(RawInputs& out) noexcept {
    if (!open_) return Status::NotOpen;
    write_pending_fail_ = false;
    if (!source_->next(frame_)) {
        if (!source_->ended()) ++underruns_;
        return Status::ReadError;
    }
    ++frames_;
    write_pending_fail_ = frame_.write_fails;
    if (frame_.read_status != Status::Ok) return frame_.read_status;
    out = frame_.raw;
    return Status::Ok;
}

double ReplayDaq::quantise(double v) const noexcept {
    return dac_ ? dac_->volts(dac_->code(v)) : v;
}

Status ReplayDaq::write(double valve_volts) noexcept {
    if (!open_) return Status::NotOpen;
    const double v = valve_stage_.command(valve_volts);
    if (write_pending_fail_) {
        write_pending_fail_ = false;  // the recorded tick's one failed write
        return Status::WriteError;
    }
    drive(v);
    return Status::Ok;
}

Status ReplayDaq::safe() noexcept {
    if (!open_) return Status::NotOpen;
    const double v = valve_stage_.safe();
    if (write_pending_fail_) {
        write_pending_fail_ = false;
        return Status::WriteError;
    }
    drive(v);
    return Status::Ok;
}

}  // namespace suspd::drivers
