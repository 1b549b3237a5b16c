// The control socket's workers: requests that wait on the loop (up to a second or two when
// it stalls) or on files (a slow disk) run here, never on the socket's thread, so status is
// answered at once and a slow request holds nobody else up. Two lanes, one thread each:
// loop commands (disarm first in line) and file work. Each finished request is handed back
// with its client's id, and the server is woken through an eventfd.
#pragma once
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "suspd/protocol/command_handler.hpp"
#include "suspd/protocol/control_protocol.hpp"

namespace suspd::daemon::detail {

struct Finished {
    std::uint64_t client = 0;
    std::string reply;  // encoded, '\n'-terminated
};

class RequestLanes {
public:
    explicit RequestLanes(CommandHandler& handler);  // throws std::runtime_error (eventfd)
    ~RequestLanes();                                  // finishes the running requests, drops the queued
    RequestLanes(const RequestLanes&) = delete;
    RequestLanes& operator=(const RequestLanes&) = delete;

    void submit(RequestLane lane, std::uint64_t client, std::string line, Origin from);
    std::vector<Finished> take_finished();
    int wake_fd() const noexcept { return done_fd_; }  // readable when something finished

private:
    struct Job {
        std::uint64_t client;
        std::string line;
        Origin from;
    };
    struct Lane {
        std::deque<Job> jobs;
        std::condition_variable cv;
        std::thread thread;
    };
    void work(Lane& lane);

    CommandHandler& handler_;
    int done_fd_ = -1;
    std::mutex m_;
    bool stopping_ = false;
    Lane loop_, files_;
    std::vector<Finished> finished_;
};

}  // namespace suspd::daemon::detail
