// The replay backend on its own: frames in, the recorded backend's output side out, without
// allocating on the real-time side; the prefetching source.
#include <catch2/catch.hpp>

#include "../daemon/temp_file.hpp"
#include "no_alloc.hpp"
#include "suspd/config/daemon_config.hpp"
#include "suspd/drivers/replay_daq.hpp"
#include "suspd/recording/replay_input.hpp"

using namespace suspd;

namespace {

struct Frames final : drivers::ReplaySource {
    std::vector<drivers::ReplayFrame> f;
    std::size_t at = 0;
    bool next(drivers::ReplayFrame& out) noexcept override {
        if (at >= f.size()) return false;
        out = f[at++];
        return true;
    }
    bool ended() const noexcept override { return at >= f.size(); }
    void rewind() override { at = 0; }
};

drivers::ChannelMap map() {
    // The bench's wiring; the valve's range and safe voltage as the tests need them.
    drivers::ChannelMap m = config::load_daemon_config(std::string(SUSPD_SOURCE_DIR) + "/config/sim.yaml").channels;
    m.valve.slew_v_per_s = 0.0;
    m.valve.v_min = 0.0;
    m.valve.v_max = 10.0;
    m.valve.safe_v = 1.5;
    return m;
}

}  // namespace

TEST_CASE("replay daq: hands over the frames in order, replays recorded read failures, then ReadError at the end") {
    auto src = std::make_unique<Frames>();
    for (std::uint32_t k = 0; k < 3; ++k) {
        drivers::ReplayFrame fr;
        fr.raw.counter[0] = 100 + k;
        fr.raw.ai[1] = 2000 + k;
        fr.read_status = k == 1 ? drivers::Status::Timeout : drivers::Status::Ok;
        src->f.push_back(fr);
    }
    drivers::ReplayDaq daq({}, std::move(src));
    daq.open(map());
    CHECK(daq.last_written() == 1.5);  // open() leaves the valve safe
    drivers::RawInputs in;
    CHECK(daq.read(in) == drivers::Status::Ok);
    CHECK(in.counter[0] == 100);
    CHECK(in.ai[1] == 2000);
    CHECK(daq.read(in) == drivers::Status::Timeout);
    CHECK(daq.read(in) == drivers::Status::Ok);
    CHECK(in.counter[0] == 102);
    CHECK(daq.ended());
    CHECK(daq.read(in) == drivers::Status::ReadError);
    CHECK(daq.underruns() == 0);  // ended, not behind
    daq.open(map());              // open() starts the same frames again
    CHECK(daq.read(in) == drivers::Status::Ok);
    CHECK(in.counter[0] == 100);
}

TEST_CASE("replay daq: the valve stage and the recorded backend's quantisation decide what was written") {
    drivers::ReplayDaqConfig sim;
    sim.dac_bits = 16;
    auto src = std::make_unique<Frames>();
    src->f.resize(4);
    src->f[2].write_fails = true;
    drivers::ReplayDaq daq(sim, std::move(src));
    daq.open(map());
    drivers::RawInputs in;
    REQUIRE(daq.read(in) == drivers::Status::Ok);
    CHECK(daq.write(5.00001) == drivers::Status::Ok);
    const double lsb = 20.0 / 65535.0;
    CHECK(std::fabs(daq.last_written() - 5.00001) <= lsb / 2);
    CHECK(daq.last_written() != 5.00001);  // on a code, as the simulated DAC wrote it
    CHECK(daq.write(12.0) == drivers::Status::Ok);
    CHECK(daq.valve_clamped());
    CHECK(daq.last_written() <= 10.0);
    REQUIRE(daq.read(in) == drivers::Status::Ok);
    REQUIRE(daq.read(in) == drivers::Status::Ok);  // frame 2: its write failed on the bench
    const double before = daq.last_written();
    CHECK(daq.write(3.0) == drivers::Status::WriteError);
    CHECK(daq.last_written() == before);
    CHECK(daq.safe() == drivers::Status::Ok);  // the tick's retry of safe() went through

    drivers::ReplayDaq card({}, std::make_unique<Frames>());
    card.open(map());
    CHECK(card.write(5.00001) == drivers::Status::Ok);
    CHECK(card.last_written() == 5.00001);  // the card's backend records the volts it converted
}

TEST_CASE("replay daq: bad rates, DAC ranges and slot counts are refused at construction") {
    drivers::ReplayDaqConfig c;
    c.control_rate_hz = 0.0;
    CHECK_THROWS_AS(drivers::ReplayDaq(c, std::make_unique<Frames>()), drivers::DaqError);
    c = {};
    c.dac_bits = 40;
    CHECK_THROWS_AS(drivers::ReplayDaq(c, std::make_unique<Frames>()), drivers::DaqError);
    c = {};
    c.slots.count = 9;
    CHECK_THROWS_AS(drivers::ReplayDaq(c, std::make_unique<Frames>()), drivers::DaqError);
    CHECK_THROWS_AS(drivers::ReplayDaq({}, nullptr), drivers::DaqError);
}

TEST_CASE("replay daq: read, write and safe allocate nothing") {
    auto src = std::make_unique<Frames>();
    src->f.resize(1000);
    drivers::ReplayDaqConfig sim;
    sim.dac_bits = 16;
    drivers::ReplayDaq daq(sim, std::move(src));
    daq.open(map());
    drivers::RawInputs in;
    test::NoAllocScope guard;
    for (int k = 0; k < 1000; ++k) {
        (void)daq.read(in);
        (void)daq.write(0.01 * k);
        if (k % 100 == 0) (void)daq.safe();
    }
    CHECK(guard.allocations() == 0);
}

TEST_CASE("replay input: a recorded write failure is the DaqError latched on a good read, at its first tick only") {
    daemon::TickRecord prev, r;
    r.state = daemon::LoopState::Fault;
    r.fault = daemon::FaultCause::DaqError;
    r.daq_status = 0;
    prev.state = daemon::LoopState::Armed;
    CHECK(daemon::replay_frame(r, &prev).write_fails);
    prev.state = daemon::LoopState::Fault;
    CHECK_FALSE(daemon::replay_frame(r, &prev).write_fails);
    r.daq_status = static_cast<std::uint8_t>(drivers::Status::ReadError);
    prev.state = daemon::LoopState::Armed;
    const drivers::ReplayFrame f = daemon::replay_frame(r, &prev);
    CHECK_FALSE(f.write_fails);
    CHECK(f.read_status == drivers::Status::ReadError);
    r.daq_status = 200;  // not a status: read as a good read
    CHECK(daemon::replay_frame(r, &prev).read_status == drivers::Status::Ok);
}

TEST_CASE("replay input: the prefetching source gives every tick of the file in order, then ends; rewind starts again") {
    test::TempFile f("prefetch");
    {
        daemon::RecordingWriter w(64);
        REQUIRE(w.open(f.path, "{}"));
        for (std::uint64_t k = 0; k < 5000; ++k) {
            daemon::TickRecord t;
            t.tick = k;
            t.counter[0] = static_cast<std::uint32_t>(k * 3);
            t.ai[2] = static_cast<std::uint32_t>(k);
            REQUIRE(w.append(t));
        }
        REQUIRE(w.close());
    }
    daemon::PrefetchedRecording src(f.path, 256);  // a ring far smaller than the file
    for (int pass = 0; pass < 2; ++pass) {
        std::uint64_t k = 0;
        drivers::ReplayFrame fr;
        while (!src.ended()) {
            if (!src.next(fr)) continue;  // behind: the loop would read ReadError here
            REQUIRE(fr.raw.counter[0] == k * 3);
            REQUIRE(fr.raw.ai[2] == k);
            ++k;
        }
        CHECK(k == 5000);
        CHECK(src.tail_message() == "clean");
        src.rewind();
    }
    CHECK_THROWS(daemon::PrefetchedRecording("/nonexistent/x.rec"));
}

TEST_CASE("replay input: the header's calibration, rate and backend are parsed, and bad ones named") {
    const nlohmann::json h = {{"rate_hz", 2000.0},
                              {"backend", "replay"},
                              {"replayed_backend", "sim"},
                              {"controller", "smc"},
                              {"gains", {{"lambda", 15}}},
                              {"daq",
                               {{"maxdata", 65535},
                                {"ai",
                                 {{{"slot", 0},
                                   {"signal", "accel"},
                                   {"to_volts", {{"origin", 0.0}, {"order", 1}, {"coefficients", {-10.0, 20.0 / 65535}}}}}}}}}};
    const daemon::RecordedSetup s = daemon::parse_recorded_setup(h.dump());
    CHECK(s.backend == "sim");
    CHECK(s.rate_hz == 2000.0);
    REQUIRE(s.have_slots);
    CHECK(s.slots.count == 1);
    CHECK(s.slots.signal[0] == drivers::AiSlots::Signal::Accel);
    CHECK(s.slots.to_volts[0].eval(65535) == Approx(10.0));
    CHECK(daemon::replay_daq_config(s).dac_bits == 16);
    nlohmann::json bad = h;
    bad["daq"]["ai"][0]["signal"] = "tyre";
    CHECK_THROWS_WITH(daemon::parse_recorded_setup(bad.dump()), Catch::Contains("daq.ai[0].signal"));
    bad = h;
    bad["daq"]["ai"][0]["to_volts"]["order"] = 7;
    CHECK_THROWS_WITH(daemon::parse_recorded_setup(bad.dump()), Catch::Contains("order"));
    bad = h;
    bad["daq"]["maxdata"] = -1;
    CHECK_THROWS_WITH(daemon::parse_recorded_setup(bad.dump()), Catch::Contains("maxdata"));
    CHECK_THROWS(daemon::parse_recorded_setup("{not json"));
    CHECK_THROWS(daemon::parse_recorded_setup("[]"));
}
