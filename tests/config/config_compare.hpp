// Field-by-field, bit-exact comparison of two daemon configs (every value a loader sets;
// not file, files, text, which say where the values came from).
#pragma once
#include <catch2/catch.hpp>

#include "suspd/config/daemon_config.hpp"
#include "suspd/control/gain_table.hpp"

namespace suspd_test {

inline void check_same_analog(const suspd::drivers::AnalogInput& a, const suspd::drivers::AnalogInput& b) {
    CHECK(a.channel == b.channel);
    CHECK(a.range == b.range);
    CHECK(a.aref == b.aref);
    CHECK(a.gain == b.gain);
    CHECK(a.offset == b.offset);
}

inline void check_same_position(const suspd::drivers::PositionChannel& a, const suspd::drivers::PositionChannel& b) {
    CHECK(a.kind == b.kind);
    CHECK(a.counter.counter == b.counter.counter);
    CHECK(a.counter.pfi_a == b.counter.pfi_a);
    CHECK(a.counter.pfi_b == b.counter.pfi_b);
    CHECK(a.counter.pfi_z == b.counter.pfi_z);
    CHECK(a.counter.m_per_count == b.counter.m_per_count);
    CHECK(a.counter.direction == b.counter.direction);
    check_same_analog(a.analog, b.analog);
}

inline void check_same_channels(const suspd::drivers::ChannelMap& a, const suspd::drivers::ChannelMap& b) {
    CHECK(a.device == b.device);
    CHECK(a.board == b.board);
    CHECK(a.calibration_file == b.calibration_file);
    check_same_position(a.chassis, b.chassis);
    check_same_position(a.wheel, b.wheel);
    check_same_position(a.road, b.road);
    check_same_analog(a.accel, b.accel);
    CHECK(a.valve.channel == b.valve.channel);
    CHECK(a.valve.range == b.valve.range);
    CHECK(a.valve.v_min == b.valve.v_min);
    CHECK(a.valve.v_max == b.valve.v_max);
    CHECK(a.valve.safe_v == b.valve.safe_v);
    CHECK(a.valve.bias_v == b.valve.bias_v);
    CHECK(a.valve.slew_v_per_s == b.valve.slew_v_per_s);
    const auto &r = a.road_servo, &q = b.road_servo;
    CHECK(r.enabled == q.enabled);
    CHECK(r.channel == q.channel);
    CHECK(r.range == q.range);
    CHECK(r.volts_per_m == q.volts_per_m);
    CHECK(r.offset_v == q.offset_v);
    CHECK(r.stroke_m == q.stroke_m);
    CHECK(r.max_velocity == q.max_velocity);
    CHECK(r.max_acceleration == q.max_acceleration);
    CHECK(r.ramp_s == q.ramp_s);
    CHECK(r.max_following_error == q.max_following_error);
    CHECK(r.following_error_s == q.following_error_s);
    CHECK(a.zero_samples == b.zero_samples);
}

inline void check_same_config(const suspd::config::DaemonConfig& a, const suspd::config::DaemonConfig& b) {
    CHECK(a.backend == b.backend);
    check_same_channels(a.channels, b.channels);
    CHECK(a.loop.rate_hz == b.loop.rate_hz);
    CHECK(a.loop.priority == b.loop.priority);
    CHECK(a.loop.cpu == b.loop.cpu);
    CHECK(a.loop.controller == b.loop.controller);
    CHECK(a.loop.prefault_stack_kib == b.loop.prefault_stack_kib);
    CHECK(a.loop.prefault_heap_kib == b.loop.prefault_heap_kib);
    CHECK(a.model.ms0 == b.model.ms0);
    CHECK(a.model.ks == b.model.ks);
    CHECK(a.model.Aas == b.model.Aas);
    CHECK(a.model.kin == b.model.kin);
    for (const auto& f : suspd::control::gain_fields()) {
        INFO(f.key);
        CHECK(f.get(a.gains) == f.get(b.gains));
    }
    CHECK(a.gains_file == b.gains_file);
    CHECK(a.estimator.accel_noise == b.estimator.accel_noise);
    CHECK(a.estimator.position_noise == b.estimator.position_noise);
    CHECK(a.estimator.model_ac_coupling == b.estimator.model_ac_coupling);
    CHECK(a.estimator.ac_corner_hz == b.estimator.ac_corner_hz);
    CHECK(a.estimator.wheel_velocity_tau == b.estimator.wheel_velocity_tau);
    const auto &s = a.supervisor, &t = b.supervisor;
    CHECK(s.enabled == t.enabled);
    CHECK(s.rattle_space == t.rattle_space);
    CHECK(s.deflection_frac == t.deflection_frac);
    CHECK(s.acc_limit == t.acc_limit);
    CHECK(s.position_limit == t.position_limit);
    CHECK(s.stuck_s == t.stuck_s);
    CHECK(s.max_consecutive_overruns == t.max_consecutive_overruns);
    CHECK(s.max_saturated_s == t.max_saturated_s);
    CHECK(s.max_gap_s == t.max_gap_s);
    CHECK(s.max_daq_errors == t.max_daq_errors);
    CHECK(a.socket.path == b.socket.path);
    CHECK(a.socket.group == b.socket.group);
    CHECK(a.recording.dir == b.recording.dir);
    CHECK(a.recording.queue_ticks == b.recording.queue_ticks);
    CHECK(a.recording.block_ticks == b.recording.block_ticks);
    CHECK(a.sim.scenario == b.sim.scenario);
    CHECK(a.sim.repeat == b.sim.repeat);
    CHECK(a.sim.servo.bandwidth_hz == b.sim.servo.bandwidth_hz);
    CHECK(a.sim.servo.damping == b.sim.servo.damping);
    CHECK(a.metrics_weighting == b.metrics_weighting);
}

}  // namespace suspd_test
