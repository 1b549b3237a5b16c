// The Comedi backend: an NI PCI-6229 (ni_pcimio) through comedilib, over the ComediApi seam.
// A tick costs at most two ioctls: one instruction list with every input, one valve write.
#pragma once
#include <array>
#include <atomic>
#include <string>
#include <vector>

#include "suspd/drivers/comedi_api.hpp"
#include "suspd/drivers/daq.hpp"

namespace suspd::drivers {

class ComediDaq final : public Daq {
public:
    // \note Not real-time safe. `control_rate_hz` turns the valve's slew limit (V/s) into a
    // per-write step.
    explicit ComediDaq(ComediApi api, double control_rate_hz = 1000.0);
    ~ComediDaq() override;
    // The instruction list points into this object: it must not move.
    ComediDaq(const ComediDaq&) = delete;
    ComediDaq& operator=(const ComediDaq&) = delete;

    const char* backend() const noexcept override { return "comedi"; }

    // \note Not real-time safe. Opens map.device, checks the board, finds the subdevices,
    // loads the calibration, configures the counters (X4 quadrature), preallocates the
    // tick's instruction list, then writes the safe voltage. Throws DaqError (nothing
    // written to the valve) on any failure.
    void open(const ChannelMap& map) override;
    // \note Not real-time safe. Writes the safe voltage, then closes the device.
    void close() noexcept override;
    const AiSlots& ai_slots() const noexcept override { return slots_; }

    // \note Real-time: one comedi_do_insnlist holding every AI channel and counter.
    Status read(RawInputs& out) noexcept override;
    // \note Real-time: one comedi_data_write of the valve code (range clamp, slew limit,
    // AO polynomial, code clamped to [0, maxdata]). A non-finite command writes safe.
    Status write(double valve_volts) noexcept override;
    // \note Real-time and async-exit safe: one comedi_data_write of the precomputed safe code.
    Status safe() noexcept override;
    double last_written() const noexcept override { return last_v_; }

    // Calibration fall-backs etc. found by open(), for the daemon to log.
    const std::vector<std::string>& warnings() const noexcept { return warnings_; }
    // errno of the last failed read/write (0 if none).
    int last_errno() const noexcept { return errno_; }
    bool is_open() const noexcept { return open_.load(std::memory_order_relaxed); }
    const std::string& board_name() const noexcept { return board_; }
    // Instructions in the tick's list (#AI slots + #counters used).
    int insn_count() const noexcept { return static_cast<int>(list_.n_insns); }
    // The code the valve's AO polynomial gives for a voltage, clamped to [0, maxdata].
    lsampl_t valve_code(double volts) const noexcept;

private:
    static constexpr int kMaxInsns = RawInputs::kMaxAi + 2;

    // Set-up steps of open() (comedi_setup.cpp); each throws DaqError naming what to do.
    void find_subdevices(ComediHandle h, const ChannelMap& map);
    void check_ranges(ComediHandle h, const ChannelMap& map);
    void load_calibration(ComediHandle h, const ChannelMap& map);
    void configure_counter(ComediHandle h, int counter, const char* signal, int pfi_a, int pfi_b,
                           int pfi_z);
    void build_insn_list(const ChannelMap& map);
    void close_handle() noexcept;

    ComediApi api_;
    double rate_hz_;
    ComediHandle h_ = nullptr;
    std::atomic<bool> open_{false};
    std::string device_, board_;
    std::vector<std::string> warnings_;

    int ai_sub_ = -1, ao_sub_ = -1;
    std::array<int, 2> counter_sub_{-1, -1};
    std::array<bool, 2> counter_used_{false, false};
    AiSlots slots_{};

    // Valve
    unsigned ao_chan_ = 0, ao_range_ = 0;
    lsampl_t ao_maxdata_ = 65535;
    Poly ao_poly_{};            // volts -> code
    double v_min_ = 0.0, v_max_ = 10.0, safe_v_ = 0.0, max_step_ = 0.0;
    lsampl_t safe_code_ = 0;
    double last_v_ = 0.0;

    // The tick's instruction list and the data it reads into (preallocated at open()).
    std::array<comedi_insn, kMaxInsns> insns_{};
    comedi_insnlist list_{0, nullptr};
    std::array<lsampl_t, RawInputs::kMaxAi> ai_data_{};
    std::array<lsampl_t, 2> counter_data_{};
    int errno_ = 0;
};

}  // namespace suspd::drivers
