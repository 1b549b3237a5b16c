#include "suspd/offline/experiment_run.hpp"

#include <cmath>
#include <stdexcept>

#include "suspd/offline/report_builder.hpp"
#include "suspd/realtime/experiment_plan.hpp"
#include "suspd/realtime/pipeline.hpp"
#include "suspd/service/backend.hpp"
#include "suspd/service/status_json.hpp"

namespace suspd::daemon {

namespace {

// Marks from the sequencer go straight to the writer (and the live feed), in tick order.
struct MarkFeed {
    RecordingWriter* writer = nullptr;
    const std::function<void(const EventRecord&)>* on_event = nullptr;
    ReportBuilder* live = nullptr;
    static void push(void* self, std::uint64_t tick, const char* text) noexcept {
        auto* f = static_cast<MarkFeed*>(self);
        const EventRecord e = make_event(tick, EventKind::Experiment, text);
        f->writer->append(e);
        if (f->live != nullptr) f->live->add_event(e);
        if (*f->on_event) (*f->on_event)(e);
    }
};

}  // namespace

std::string experiment_recording_header(const config::DaemonConfig& cfg, const std::string& backend,
                                        const drivers::AiSlots* slots, const config::ExperimentSpec& spec) {
    nlohmann::json h = recording_header(cfg, backend, slots);
    h["experiment"] = {{"name", spec.name}, {"file", spec.file}, {"text", spec.text}};
    return h.dump();
}

ExperimentRunResult run_experiment_sim(const config::DaemonConfig& cfg, const config::ExperimentSpec& spec,
                                       const ExperimentRunOptions& opt) {
    if (!cfg.channels.road_servo.enabled)
        throw std::invalid_argument("the channel map of " + cfg.file +
                                    " has no road servo (channels.road_servo.enabled is false)");
    if (cfg.sim.road != "servo")
        throw std::invalid_argument("sim.road is '" + cfg.sim.road + "' in " + cfg.file +
                                    ": the simulated plate does not follow the road servo; an experiment needs sim.road: servo");
    const double rate = cfg.loop.rate_hz;
    const ExperimentPlan plan = make_experiment_plan(spec, cfg.channels, rate);

    std::unique_ptr<drivers::Daq> daq = make_daq(cfg, "sim");
    daq->open(cfg.channels);
    PipelineSpec ps = pipeline_spec(cfg);
    if (!spec.gains_file.empty()) ps.gains = config::load_gains_file(spec.gains_file);
    Pipeline pipe(*daq, cfg.channels, ps);

    RecordingWriter writer(static_cast<std::size_t>(cfg.recording.block_ticks));
    const std::string header = experiment_recording_header(cfg, "sim", &daq->ai_slots(), spec);
    if (!writer.open(opt.recording, header)) throw std::runtime_error(writer.error());
    std::optional<ReportBuilder> live;
    if (opt.live_report) {
        ReportOptions ro;
        ro.traces = true;
        live.emplace(opt.recording, header, ro);
    }

    MarkFeed feed{&writer, &opt.on_event, live ? &*live : nullptr};
    ExperimentSequencer seq;
    seq.set_mark_sink(&MarkFeed::push, &feed);

    ExperimentRunResult res;
    res.recording = opt.recording;
    const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / rate));
    const auto max_zero = static_cast<std::uint64_t>(std::llround(opt.max_zeroing_s * rate));
    bool started = false;
    std::uint64_t k = 0;
    auto one_tick = [&](std::uint64_t tick) {
        const TickRecord& r = pipe.tick().run(tick, static_cast<std::int64_t>(tick) * period_ns, 0);
        writer.append(r);
        if (live) live->add_tick(r);
        if (opt.on_tick) opt.on_tick(r);
    };
    for (;; ++k) {
        if (!started && pipe.tick().zeroed() && pipe.tick().state() == LoopState::Idle) {
            if (const char* why = seq.start(&plan, pipe, k)) throw std::runtime_error(std::string("experiment: ") + why);
            started = true;
        }
        if (!started && pipe.tick().state() == LoopState::Fault)
            throw std::runtime_error(std::string("experiment: FAULT (") + to_string(pipe.tick().last_fault()) +
                                     ") before the experiment could start");
        if (!started && k > max_zero) throw std::runtime_error("experiment: the sensors were not zeroed in time");
        if (opt.stop_at_tick > 0 && k == opt.stop_at_tick) seq.request_stop();
        seq.before_tick(pipe, k);
        one_tick(k);
        if (started && !seq.active()) break;
    }
    // As the daemon's loop does on its way out: the road home, then one disarmed tick.
    const RoadShaper* road = pipe.road();
    for (long n = road != nullptr ? road->home_ticks() : 0; n > 0 && !road->at_rest(); --n) one_tick(++k);
    pipe.tick().disarm();
    one_tick(++k);

    res.end = seq.progress();
    res.ticks = k + 1;
    res.sim_seconds = static_cast<double>(k + 1) / rate;
    if (!writer.close()) throw std::runtime_error("recording " + opt.recording + ": " + writer.error());
    res.lost_records = writer.lost_ticks() + writer.lost_events();
    if (live) res.report = live->finish();
    daq->close();
    return res;
}

}  // namespace suspd::daemon
