#include "suspd/recording/replay_input.hpp"

#include <chrono>
#include <cmath>
#include <utility>

namespace suspd::daemon {

namespace {

using nlohmann::json;

const json* find(const json& j, const char* key) {
    const auto it = j.find(key);
    return it == j.end() || it->is_null() ? nullptr : &*it;
}

std::string string_or_empty(const json& j, const char* key) {
    const json* v = find(j, key);
    return v != nullptr && v->is_string() ? v->get<std::string>() : std::string();
}

bool parse_signal(const std::string& s, drivers::AiSlots::Signal& out) {
    using S = drivers::AiSlots::Signal;
    if (s == "chassis") out = S::Chassis;
    else if (s == "wheel") out = S::Wheel;
    else if (s == "road") out = S::Road;
    else if (s == "accel") out = S::Accel;
    else return false;
    return true;
}

drivers::AiSlots parse_slots(const json& daq) {
    drivers::AiSlots slots;
    const json* maxdata = find(daq, "maxdata");
    if (maxdata == nullptr || !maxdata->is_number_unsigned() || maxdata->get<std::uint64_t>() == 0 ||
        maxdata->get<std::uint64_t>() > 0xFFFFFFFFu)
        throw std::runtime_error("header: daq.maxdata is missing or not a positive 32-bit integer");
    slots.maxdata = maxdata->get<std::uint32_t>();
    const json* ai = find(daq, "ai");
    if (ai == nullptr || !ai->is_array() || ai->size() > static_cast<std::size_t>(drivers::RawInputs::kMaxAi))
        throw std::runtime_error("header: daq.ai is missing or holds more than 4 slots");
    for (std::size_t i = 0; i < ai->size(); ++i) {
        const json& a = (*ai)[i];
        const std::string where = "header: daq.ai[" + std::to_string(i) + "]";
        if (!a.is_object()) throw std::runtime_error(where + " is not an object");
        if (!parse_signal(string_or_empty(a, "signal"), slots.signal[i]))
            throw std::runtime_error(where + ".signal is not one of chassis, wheel, road, accel");
        const json* tv = find(a, "to_volts");
        if (tv == nullptr || !tv->is_object()) throw std::runtime_error(where + ".to_volts is missing");
        const json* order = find(*tv, "order");
        const json* origin = find(*tv, "origin");
        const json* c = find(*tv, "coefficients");
        if (order == nullptr || !order->is_number_integer() || order->get<std::int64_t>() < 0 || order->get<std::int64_t>() > 3)
            throw std::runtime_error(where + ".to_volts.order is not 0..3");
        if (origin == nullptr || !origin->is_number() || !std::isfinite(origin->get<double>()))
            throw std::runtime_error(where + ".to_volts.origin is not a finite number");
        drivers::Poly& p = slots.to_volts[i];
        p.order = order->get<int>();
        p.origin = origin->get<double>();
        if (c == nullptr || !c->is_array() || c->size() != static_cast<std::size_t>(p.order) + 1)
            throw std::runtime_error(where + ".to_volts.coefficients must hold order+1 numbers");
        for (std::size_t k = 0; k < c->size(); ++k) {
            if (!(*c)[k].is_number()) throw std::runtime_error(where + ".to_volts.coefficients holds a non-number");
            p.c[k] = (*c)[k].get<double>();
            if (!std::isfinite(p.c[k])) throw std::runtime_error(where + ".to_volts.coefficients holds a non-finite number");
        }
    }
    slots.count = static_cast<int>(ai->size());
    return slots;
}

}  // namespace

RecordedSetup parse_recorded_setup(const std::string& header_json) {
    const json h = json::parse(header_json, nullptr, false);
    if (h.is_discarded() || !h.is_object()) throw std::runtime_error("header: not a JSON object");
    RecordedSetup s;
    s.backend = string_or_empty(h, "backend");
    // A recording of a replay replays the inputs of the backend it replayed.
    if (s.backend == "replay") s.backend = string_or_empty(h, "replayed_backend");
    s.origin = string_or_empty(h, "origin");
    if (s.origin.empty()) s.origin = find(h, "scenario") != nullptr ? "sim" : "run";
    const json* rate = find(h, "rate_hz");
    // Up to the simulated bench's fastest control rate; the daemon's own range is narrower.
    if (rate == nullptr || !rate->is_number() || !(rate->get<double>() >= 1.0 && rate->get<double>() <= 1.0e5))
        throw std::runtime_error("header: rate_hz is missing or not a number of Hz in [1, 100000]");
    s.rate_hz = rate->get<double>();
    if (const json* daq = find(h, "daq"); daq != nullptr && daq->is_object()) {
        s.slots = parse_slots(*daq);
        s.have_slots = true;
    }
    s.config_text = string_or_empty(h, "config");
    if (const json* sc = find(h, "scenario"); sc != nullptr && sc->is_object()) s.scenario = *sc;
    if (const json* g = find(h, "gains"); g != nullptr && g->is_object()) s.gains = *g;
    s.controller = string_or_empty(h, "controller");
    s.suspd_version = string_or_empty(h, "suspd_version");
    if (const json* b = find(h, "build"); b != nullptr && b->is_object()) s.build = string_or_empty(*b, "git");
    return s;
}

drivers::ReplayDaqConfig replay_daq_config(const RecordedSetup& s) {
    if (!s.have_slots) throw std::runtime_error("header: no daq section (the calibration in force); cannot convert the raw codes");
    drivers::ReplayDaqConfig c;
    c.slots = s.slots;
    c.control_rate_hz = s.rate_hz;
    if (s.backend == "sim") c.dac_bits = 16;  // SimDaq's AO: 16 bits over +-10 V, as the 6229's
    return c;
}

drivers::ReplayFrame replay_frame(const TickRecord& r, const TickRecord* prev) noexcept {
    drivers::ReplayFrame f;
    for (std::size_t i = 0; i < 2; ++i) f.raw.counter[i] = r.counter[i];
    for (std::size_t i = 0; i < 4; ++i) f.raw.ai[i] = r.ai[i];
    f.raw.t_ns = r.t_ns;
    const auto st = static_cast<drivers::Status>(r.daq_status);
    f.read_status = st == drivers::Status::ReadError || st == drivers::Status::Timeout ? st : drivers::Status::Ok;
    f.write_fails = st == drivers::Status::Ok && r.state == LoopState::Fault && r.fault == FaultCause::DaqError &&
                    (prev == nullptr || prev->state != LoopState::Fault);
    return f;
}

PrefetchedRecording::PrefetchedRecording(std::string path, std::size_t ring_frames)
    : path_(std::move(path)), ring_(ring_frames) {
    if (!reader_.open(path_)) throw std::runtime_error(reader_.error());
    thread_ = std::thread([this] { produce(); });
}

PrefetchedRecording::~PrefetchedRecording() { stop_thread(); }

void PrefetchedRecording::stop_thread() noexcept {
    stop_.store(true, std::memory_order_release);
    if (thread_.joinable()) thread_.join();
}

void PrefetchedRecording::produce() noexcept {
    RecordingBlock b;
    TickRecord prev{};
    bool have_prev = false;
    try {
        while (!stop_.load(std::memory_order_acquire) && reader_.next_block(b)) {
            if (b.kind != BlockKind::Ticks) continue;
            for (const TickRecord& r : b.ticks) {
                const drivers::ReplayFrame f = replay_frame(r, have_prev ? &prev : nullptr);
                prev = r;
                have_prev = true;
                while (!ring_.try_push(f)) {
                    if (stop_.load(std::memory_order_acquire)) return;
                    std::this_thread::sleep_for(std::chrono::milliseconds(2));
                }
            }
        }
        const ReadStatus& st = reader_.status();
        tail_ = st.tail == TailState::Clean ? std::string("clean") : std::string(to_string(st.tail)) + ": " + st.message;
    } catch (const std::exception& e) {  // bad_alloc on a huge block: the replay just ends there
        tail_ = std::string("read failed: ") + e.what();
    }
    done_.store(true, std::memory_order_release);
}

bool PrefetchedRecording::next(drivers::ReplayFrame& out) noexcept { return ring_.try_pop(out); }

bool PrefetchedRecording::ended() const noexcept {
    return done_.load(std::memory_order_acquire) && ring_.empty_approx();
}

void PrefetchedRecording::rewind() {
    stop_thread();
    drivers::ReplayFrame f;
    while (ring_.try_pop(f)) {
    }
    RecordingReader fresh;
    if (!fresh.open(path_)) throw std::runtime_error(fresh.error());
    reader_ = std::move(fresh);
    stop_.store(false, std::memory_order_release);
    done_.store(false, std::memory_order_release);
    tail_.clear();
    thread_ = std::thread([this] { produce(); });
}

std::string PrefetchedRecording::tail_message() const {
    return done_.load(std::memory_order_acquire) ? tail_ : std::string("still reading");
}

}  // namespace suspd::daemon
