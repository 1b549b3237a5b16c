// Where the loop sends each tick's record: the recorder in `suspd run`, nothing offline.
// An interface so the real-time core does not depend on the recording room.
#pragma once
#include <cstdint>

#include "suspd/realtime/tick_record.hpp"

namespace suspd::daemon {

class TickSink {
public:
    virtual ~TickSink() = default;
    // \note Real-time: never blocks, never allocates; false if the record was dropped.
    virtual bool push(const TickRecord& r) noexcept = 0;
    // Records dropped so far (a full queue), for status.
    virtual std::uint64_t drops() const noexcept = 0;
};

}  // namespace suspd::daemon
