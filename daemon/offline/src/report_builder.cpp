// The report fed tick by tick (live, or from a file read twice: events, then ticks).
#include "suspd/offline/report_builder.hpp"

#include <algorithm>
#include <exception>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "suspd/offline/report_detail.hpp"

namespace suspd::daemon {

using namespace report_detail;

struct ReportBuilder::Impl {
    // An event waiting for its tick. Its text is parsed on arrival (to know whether the
    // recording is an experiment's) but judged when applied, so that a live report and a
    // file's list their warnings in the same order.
    struct Pending {
        std::uint64_t tick = 0;
        std::optional<Mark> mark;  // none: an Experiment event that is no mark
        std::string text;
    };

    Impl(std::string path, std::string_view header, const ReportOptions& o) : opt(o) {
        rep.path = std::move(path);
        rep.recording = true;
        setup = setup_from_header(rep, header, opt);
        rep.rate_hz = setup.rate_hz;
        rep.xR = setup.xR;
        rep.tyre = setup.tyre;
        rep.channels = setup.channels;
        rep.weighting = setup.weighting;
        rep.weighting_source = setup.weighting_source;
        armed.emplace(setup, opt);
    }

    // The time of an event at `tick`, from a recorded tick at (ref_tick, ref_t).
    std::optional<double> time_of(std::uint64_t tick, std::uint64_t ref_tick, double ref_t) const {
        if (rep.ticks == 0 || !(setup.rate_hz > 0.0)) return std::nullopt;
        return ref_t + (static_cast<double>(tick) - static_cast<double>(ref_tick)) / setup.rate_hz;
    }

    void apply(const Pending& p, std::optional<double> t) {
        if (p.mark) experiment.mark(*p.mark, p.tick, t);
        else if (bad_marks++ < 5) rep.warnings.push_back("the experiment event at tick " + std::to_string(p.tick) +
                                                         " is no mark: \"" + p.text + "\"");
    }

    // Every pending event up to `tick` (all of them: nullopt), in tick order.
    void apply_up_to(std::optional<std::uint64_t> tick, std::uint64_t ref_tick, double ref_t) {
        while (head < pending.size() && (!tick || pending[head].tick <= *tick)) {
            apply(pending[head], time_of(pending[head].tick, ref_tick, ref_t));
            ++head;
        }
        if (head > 64 && 2 * head > pending.size()) {
            pending.erase(pending.begin(), pending.begin() + static_cast<std::ptrdiff_t>(head));
            head = 0;
        }
    }

    ReportOptions opt;
    RecordingReport rep;
    Setup setup;
    std::optional<ArmedSegmenter> armed;  // until the first experiment mark
    ExperimentSegmenter experiment{setup, opt, rep.warnings};
    bool marks = false;
    std::vector<Pending> pending;  // sorted by tick from head on (stable: file order at one tick)
    std::size_t head = 0;
    int bad_marks = 0;
    std::int64_t first_t_ns = 0;
    std::uint64_t prev_tick = 0, missing = 0, out_of_order = 0;
    double last_t = 0.0;
    bool finished = false;
};

ReportBuilder::ReportBuilder(std::string path, std::string_view header_json, const ReportOptions& opt)
    : impl_(std::make_unique<Impl>(std::move(path), header_json, opt)) {}
ReportBuilder::~ReportBuilder() = default;
ReportBuilder::ReportBuilder(ReportBuilder&&) noexcept = default;
ReportBuilder& ReportBuilder::operator=(ReportBuilder&&) noexcept = default;

void ReportBuilder::add_event(const EventRecord& e) {
    Impl& m = *impl_;
    if (e.kind != EventKind::Experiment || m.finished) return;
    Impl::Pending p{e.tick, parse_mark(event_text(e)), std::string(event_text(e))};
    if (p.mark && !m.marks) {
        // An experiment's recording is reported by its windows: the armed segments so far
        // (a live report's, before the first mark arrived) are not needed.
        m.marks = true;
        m.armed.reset();
    }
    const auto at = std::upper_bound(m.pending.begin() + static_cast<std::ptrdiff_t>(m.head), m.pending.end(), e.tick,
                                     [](std::uint64_t t, const Impl::Pending& q) { return t < q.tick; });
    m.pending.insert(at, std::move(p));
}

void ReportBuilder::add_tick(const TickRecord& r) {
    Impl& m = *impl_;
    if (m.finished) return;
    RecordingReport& rep = m.rep;
    if (rep.ticks == 0) m.first_t_ns = r.t_ns;
    const bool consecutive = rep.ticks > 0 && r.tick == m.prev_tick + 1;
    if (rep.ticks > 0 && r.tick > m.prev_tick + 1) m.missing += r.tick - m.prev_tick - 1;
    if (rep.ticks > 0 && r.tick <= m.prev_tick) ++m.out_of_order;
    ++rep.ticks;
    m.prev_tick = r.tick;
    const double t = (static_cast<double>(r.t_ns) - static_cast<double>(m.first_t_ns)) * 1e-9;
    m.last_t = t;
    m.apply_up_to(r.tick, r.tick, t);
    if (m.armed) m.armed->tick(r, t, consecutive);
    else m.experiment.tick(r, t);
}

RecordingReport ReportBuilder::finish() {
    Impl& m = *impl_;
    RecordingReport& rep = m.rep;
    if (m.finished) return rep;
    m.finished = true;
    m.apply_up_to(std::nullopt, m.prev_tick, m.last_t);
    if (m.armed) {
        rep.segments = m.armed->finish();
    } else {
        ExperimentSummary s;
        std::size_t n = 0;
        rep.segments = m.experiment.finish(s, n);
        summarise(s, rep.segments, n);
        rep.experiment = std::move(s);
    }
    if (m.missing > 0 || m.out_of_order > 0) {
        rep.damaged = true;
        std::string w = std::to_string(m.missing) + " tick(s) missing";
        if (m.out_of_order > 0) w += ", " + std::to_string(m.out_of_order) + " out of order";
        w += m.marks ? " (experiment windows run on across them)" : " (segments end at each gap)";
        rep.warnings.push_back(std::move(w));
    }
    return std::move(rep);
}

namespace {

// The reader's message starts with the path, which every output already names.
std::string without_path(std::string error, const std::string& path) {
    const std::string prefix = path + ": ";
    if (error.compare(0, prefix.size(), prefix) == 0) error.erase(0, prefix.size());
    return error;
}

}  // namespace

RecordingReport analyse_recording(const std::string& path, const ReportOptions& opt) {
    RecordingReport rep;
    rep.path = path;
    std::optional<ReportBuilder> b;
    bool built = false;
    try {
        RecordingReader events;
        if (!events.open(path)) {
            rep.error = without_path(events.error(), path);
            return rep;
        }
        rep.recording = true;
        b.emplace(path, events.header_json(), opt);
        // First pass: the events, wherever in the file the recorder put them.
        (void)events.for_each({}, [&b](const EventRecord& e) { b->add_event(e); });
        // Second: the ticks.
        RecordingReader ticks;
        if (!ticks.open(path)) throw std::runtime_error(without_path(ticks.error(), path));
        const ReadStatus& st = ticks.for_each([&b](const TickRecord& t) { b->add_tick(t); }, {});
        rep = b->finish();
        built = true;
        if (!st.gaps.empty()) {
            rep.damaged = true;
            rep.warnings.push_back(std::to_string(st.gaps.size()) + " damaged region(s), " +
                                   std::to_string(st.gap_bytes) + " bytes, skipped");
        }
        if (st.tail != TailState::Clean) {
            rep.damaged = true;
            rep.warnings.push_back(std::string("the file ends ") + to_string(st.tail) +
                                   (st.message.empty() ? std::string() : " (" + st.message + ")") +
                                   ": reported as far as it reads");
        }
    } catch (const std::exception& e) {
        // Whatever the file holds: a report of what was read, never a crash.
        if (b && !built) {
            try {
                rep = b->finish();
            } catch (const std::exception&) {
            }
        }
        if (rep.recording) rep.warnings.push_back(std::string("reading stopped: ") + e.what());
        else rep.error = e.what();
        rep.damaged = rep.recording;
    }
    return rep;
}

}  // namespace suspd::daemon
