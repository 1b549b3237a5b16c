#include "request_lanes.hpp"

#include <sys/eventfd.h>
#include <unistd.h>

#include <stdexcept>

#include "suspd/protocol/socket_util.hpp"

namespace suspd::daemon::detail {

RequestLanes::RequestLanes(CommandHandler& handler) : handler_(handler) {
    done_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
    if (done_fd_ < 0) throw std::runtime_error("control socket: eventfd: " + errno_text(errno));
    loop_.thread = std::thread([this] { work(loop_); });
    files_.thread = std::thread([this] { work(files_); });
}

RequestLanes::~RequestLanes() {
    {
        std::lock_guard lock(m_);
        stopping_ = true;
    }
    loop_.cv.notify_all();
    files_.cv.notify_all();
    loop_.thread.join();
    files_.thread.join();
    close_fd(done_fd_);
}

void RequestLanes::submit(RequestLane lane, std::uint64_t client, std::string line, Origin from) {
    Lane& l = lane == RequestLane::Files ? files_ : loop_;
    {
        std::lock_guard lock(m_);
        Job j{client, std::move(line), std::move(from)};
        // A disarm overtakes the loop commands queued before it: it must answer within a bound.
        if (lane == RequestLane::LoopUrgent)
            l.jobs.push_front(std::move(j));
        else
            l.jobs.push_back(std::move(j));
    }
    l.cv.notify_one();
}

std::vector<Finished> RequestLanes::take_finished() {
    std::uint64_t n = 0;
    [[maybe_unused]] const ssize_t r = ::read(done_fd_, &n, sizeof n);
    std::lock_guard lock(m_);
    std::vector<Finished> out;
    out.swap(finished_);
    return out;
}

void RequestLanes::work(Lane& lane) {
    for (;;) {
        Job job;
        {
            std::unique_lock lock(m_);
            lane.cv.wait(lock, [&] { return stopping_ || !lane.jobs.empty(); });
            if (stopping_) return;
            job = std::move(lane.jobs.front());
            lane.jobs.pop_front();
        }
        std::string reply;
        try {
            reply = encode_reply(dispatch(handler_, job.line, job.from));
        } catch (...) {  // only allocation can get here
            reply = "{\"ok\":false,\"error\":\"out of memory\"}\n";
        }
        {
            std::lock_guard lock(m_);
            finished_.push_back({job.client, std::move(reply)});
        }
        const std::uint64_t one = 1;
        [[maybe_unused]] const ssize_t w = ::write(done_fd_, &one, sizeof one);
    }
}

}  // namespace suspd::daemon::detail
