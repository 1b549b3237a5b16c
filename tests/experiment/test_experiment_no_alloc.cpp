// The loop's side of an experiment is real-time: the sequencer, the road shaper and the
// tick's two-output write allocate nothing, from the first segment's arm to the road home.
#include <catch2/catch.hpp>

#include <cstring>

#include "experiment_rig.hpp"
#include "no_alloc.hpp"
#include "suspd/realtime/experiment_plan.hpp"
#include "suspd/realtime/experiment_sequencer.hpp"
#include "suspd/realtime/pipeline.hpp"
#include "suspd/service/backend.hpp"

using namespace suspd;

namespace {
// Marks land in a fixed array, as the loop's queue would take them.
struct MarkBox {
    char text[64][120] = {};
    int n = 0;
    static void push(void* self, std::uint64_t, const char* t) noexcept {
        auto* b = static_cast<MarkBox*>(self);
        if (b->n < 64) std::strncpy(b->text[b->n++], t, 119);
    }
};
}  // namespace

TEST_CASE("experiment: the sequencer, the road shaper and the tick allocate nothing for a whole experiment") {
    REQUIRE(test::hook_covers_malloc());
    const config::DaemonConfig cfg = test::sim_config();
    const config::ExperimentSpec spec = config::load_experiment(test::source("tests/experiment/data/short-sine.yaml"));
    const daemon::ExperimentPlan plan = daemon::make_experiment_plan(spec, cfg.channels, cfg.loop.rate_hz);
    std::unique_ptr<drivers::Daq> daq = daemon::make_daq(cfg, "sim");
    daq->open(cfg.channels);
    daemon::Pipeline pipe(*daq, cfg.channels, daemon::pipeline_spec(cfg));
    REQUIRE(pipe.road() != nullptr);
    MarkBox box;
    daemon::ExperimentSequencer seq;
    seq.set_mark_sink(&MarkBox::push, &box);
    std::uint64_t k = 0;
    for (; !pipe.tick().zeroed(); ++k) pipe.tick().run(k, 0, 0);
    pipe.tick().run(k++, 0, 0);  // the estimator's first tick on zeroed values

    std::size_t allocations = 0;
    {
        test::NoAllocScope guard;
        REQUIRE(seq.start(&plan, pipe, k) == nullptr);
        while (seq.active() && k < 100000) {
            seq.before_tick(pipe, k);
            pipe.tick().run(k, 0, 0);
            ++k;
        }
        allocations = guard.allocations();
    }
    REQUIRE(allocations == 0);
    REQUIRE(box.n == 10);  // experiment start, 2 x (segment start, window start, window end, segment end), end
    REQUIRE(std::string(seq.progress().end_reason) == "done");
}
