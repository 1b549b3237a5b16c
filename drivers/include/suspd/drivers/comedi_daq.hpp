// The Comedi backend: an NI PCI-6229 (ni_pcimio) through comedilib, over the ComediApi seam.
// A tick costs at most two ioctls: one instruction list with every input, one write of the
// outputs (the valve alone, or the valve and the road servo in one instruction list).
#pragma once
#include <array>
#include <atomic>
#include <string>
#include <vector>

#include "suspd/drivers/comedi_api.hpp"
#include "suspd/drivers/daq.hpp"
#include "suspd/drivers/road_stage.hpp"
#include "suspd/drivers/valve_stage.hpp"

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

    // \note Not real-time safe. Opens map.device, checks the board, finds the subdevices and
    // locks them (comedi_lock on AI, AO, both counters and PFI, before any instruction reaches
    // the card; not if map.lock_subdevices is false), loads the calibration, configures the
    // counters (X4 quadrature, no index), preallocates the tick's instruction list, then writes
    // the safe voltage. With a road servo (map.road_servo.enabled) it also checks the servo's
    // AO channel and range, takes its volts -> code polynomial from the same calibration
    // (with the same fall-backs and warnings), preallocates the output list (valve, road) and,
    // after the safe voltage, writes the road's rest code (offset_v) once. Throws DaqError on
    // any failure; when a subdevice is locked by another process (EBUSY), nothing at all was
    // written.
    void open(const ChannelMap& map) override;
    // \note Not real-time safe. Writes the safe voltage, unlocks, then closes the device. It
    // leaves the road servo's AO where it is (the DAC holds it): the loop ramps the road home
    // before it stops, and a jump to the rest code here would slam the plate from wherever
    // it is (after a FAULT, say) into its rest position.
    void close() noexcept override;
    const AiSlots& ai_slots() const noexcept override { return slots_; }

    // \note Real-time: one comedi_do_insnlist holding every AI channel and counter. ETIME
    // (an AI conversion timed out) is Timeout, any other failure ReadError; last_errno() says.
    Status read(RawInputs& out) noexcept override;
    // \note Real-time: one comedi_data_write of the valve code (the ValveStage: range clamp,
    // slew limit, non-finite -> safe; then the AO polynomial, code clamped to [0, maxdata]).
    Status write(double valve_volts) noexcept override;
    // \note Real-time: with a road servo, one comedi_do_insnlist of two INSN_WRITEs: the valve
    // code as write() makes it, then the road code (the RoadStage: clamped to the stroke,
    // non-finite holds the last; then offset_v + volts_per_m * m through the servo channel's
    // polynomial). A failure is WriteError (errno in last_errno(), EIO for a short count), and
    // last_written()/last_road() keep what was written before. Without a servo: write().
    Status write_outputs(double valve_volts, double road_m) noexcept override;
    bool has_road_servo() const noexcept override { return servo_; }
    double last_road() const noexcept override { return road_.last(); }
    // \note Real-time and async-exit safe: one comedi_data_write of the precomputed safe code.
    Status safe() noexcept override;
    double last_written() const noexcept override { return valve_.last(); }
    bool valve_clamped() const noexcept override { return valve_.clamped(); }
    // errno of the last failed read/write (0 if none; EIO for a short list count).
    int last_errno() const noexcept override { return errno_; }

    // Calibration fall-backs etc. found by open(), for the daemon to log.
    const std::vector<std::string>& warnings() const noexcept override { return warnings_; }
    const ValveStage& valve_stage() const noexcept { return valve_; }
    const RoadStage& road_stage() const noexcept { return road_; }
    // The subdevices open() locked, in locking order (AI, AO, counters, PFI).
    const std::vector<int>& locked_subdevices() const noexcept { return locked_; }
    bool is_open() const noexcept { return open_.load(std::memory_order_relaxed); }
    const std::string& board_name() const noexcept { return board_; }
    // Instructions in the tick's list (#AI slots + #counters used).
    int insn_count() const noexcept { return static_cast<int>(list_.n_insns); }
    // \note Real-time: the code the valve's AO polynomial gives for a voltage, clamped to
    // [0, maxdata].
    lsampl_t valve_code(double volts) const noexcept;
    // \note Real-time: the code of the road servo's AO for a position (m from rest, not
    // clamped to the stroke), clamped to [0, maxdata]; the rest code is road_code(0).
    lsampl_t road_code(double road_m) const noexcept;

private:
    static constexpr int kMaxInsns = RawInputs::kMaxAi + 2;

    // Set-up steps of open() (comedi_setup.cpp); each throws DaqError naming what to do.
    void find_subdevices(ComediHandle h, const ChannelMap& map);
    void lock_subdevices(ComediHandle h, const ChannelMap& map);
    void check_ranges(ComediHandle h, const ChannelMap& map);
    void load_calibration(ComediHandle h, const ChannelMap& map);
    // X4 quadrature on A/B; the index (Z) input is always disabled (check_channel_map refuses
    // one: a cable-encoder drum fires it every turn).
    void configure_counter(ComediHandle h, int counter, const char* signal, int pfi_a, int pfi_b);
    void build_insn_list(const ChannelMap& map);
    void unlock_and_close(ComediHandle h) noexcept;
    void close_handle() noexcept;

    ComediApi api_;
    double rate_hz_;
    ComediHandle h_ = nullptr;
    std::atomic<bool> open_{false};
    std::string device_, board_;
    std::vector<std::string> warnings_;

    int ai_sub_ = -1, ao_sub_ = -1, pfi_sub_ = -1;
    std::array<int, 2> counter_sub_{-1, -1};
    std::vector<int> locked_;  // capacity reserved by the constructor
    std::array<bool, 2> counter_used_{false, false};
    AiSlots slots_{};

    // Valve
    unsigned ao_chan_ = 0, ao_range_ = 0;
    lsampl_t ao_maxdata_ = 65535;
    Poly ao_poly_{};            // volts -> code
    ValveStage valve_{};
    lsampl_t safe_code_ = 0;

    // Road servo (servo_ false: none wired; the output list is unused)
    bool servo_ = false;
    unsigned road_chan_ = 0, road_range_ = 0;
    lsampl_t road_maxdata_ = 65535;
    Poly road_poly_{};          // volts -> code
    RoadStage road_{};

    // The outputs' instruction list: INSN_WRITE of the valve, then of the road.
    std::array<comedi_insn, 2> out_insns_{};
    comedi_insnlist out_list_{0, nullptr};
    std::array<lsampl_t, 2> out_data_{};

    // The tick's instruction list and the data it reads into (preallocated at open()).
    std::array<comedi_insn, kMaxInsns> insns_{};
    comedi_insnlist list_{0, nullptr};
    std::array<lsampl_t, RawInputs::kMaxAi> ai_data_{};
    std::array<lsampl_t, 2> counter_data_{};
    int errno_ = 0;
};

}  // namespace suspd::drivers
