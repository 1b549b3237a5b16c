// A CommandHandler that records every call and answers as told: the control socket's tests
// drive the real protocol and server against it.
#pragma once
#include <chrono>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "suspd/protocol/command_handler.hpp"

namespace suspd::test {

using daemon::Reply;

class FakeLoop : public daemon::CommandHandler {
public:
    // What status() returns: the shape loop_control.hpp documents.
    static nlohmann::json status_data() {
        return {{"state", "IDLE"},
                {"tick", 123456},
                {"controller", "smc-ndob"},
                {"gains", {{"lambda", 12.0}, {"eta", 15.0}, {"v1", 40.0}, {"v2", 400.0}}},
                {"latency_us", {{"p50", 8.5}, {"p99", 21.0}, {"max", 35.25}}},
                {"compute_us", {{"p50", 3.0}, {"p99", 6.5}, {"max", 9.0}}},
                {"overruns", 2},
                {"drops", 0},
                {"last_fault", nullptr},
                {"recording", false}};
    }

    // Calls so far, e.g. "arm", "controller smc", "gains_set eta=15 lambda=12", "gains_load /g.yaml",
    // "experiment_start paper-exp-bump".
    std::vector<std::string> calls() const {
        std::lock_guard lock(m_);
        return calls_;
    }
    // Make `method` answer with `reply` from now on.
    void answer(const std::string& method, Reply reply) {
        std::lock_guard lock(m_);
        answers_[method] = std::move(reply);
    }
    // Make `method` throw std::runtime_error(message) (or an int when message is empty).
    void throw_on(const std::string& method, const std::string& message) {
        std::lock_guard lock(m_);
        throws_[method] = message;
    }

    Reply status() override {
        Reply r = call("status", "");
        if (r.ok && r.data.is_null()) r.data = status_data();
        return r;
    }
    Reply arm(const daemon::Origin& o) override { return call("arm", "", o); }
    Reply disarm(const daemon::Origin& o) override { return call("disarm", "", o); }
    Reply reset(const daemon::Origin& o) override { return call("reset", "", o); }
    Reply controller(const std::string& name, const daemon::Origin& o) override {
        return call("controller", " " + name, o);
    }
    Reply gains_set(const std::map<std::string, std::string>& kv, const daemon::Origin& o) override {
        std::string args;
        for (const auto& [k, v] : kv) args += " " + k + "=" + v;
        return call("gains_set", args, o);
    }
    Reply gains_load(const std::string& file, const daemon::Origin& o) override {
        return call("gains_load", " " + file, o);
    }
    Reply record_start(const std::string& file, const daemon::Origin& o) override {
        return call("record_start", " " + file, o);
    }
    Reply record_stop(const daemon::Origin& o) override { return call("record_stop", "", o); }
    Reply experiment_start(const std::string& file, const daemon::Origin& o) override {
        return call("experiment_start", " " + file, o);
    }
    Reply experiment_stop(const daemon::Origin& o) override { return call("experiment_stop", "", o); }

    // Make `method` take this long before answering (a slow disk, a stalled loop).
    void delay(const std::string& method, std::chrono::milliseconds d) {
        std::lock_guard lock(m_);
        delays_[method] = d;
    }
    // Who asked, for the last call that had an origin.
    std::string last_origin() const {
        std::lock_guard lock(m_);
        return last_origin_;
    }

private:
    Reply call(const std::string& method, const std::string& args, const daemon::Origin& o = {}) {
        std::chrono::milliseconds wait{0};
        {
            std::lock_guard lock(m_);
            if (const auto d = delays_.find(method); d != delays_.end()) wait = d->second;
        }
        std::this_thread::sleep_for(wait);  // outside the lock: other calls go on meanwhile
        std::lock_guard lock(m_);
        calls_.push_back(method + args);
        if (method != "status") last_origin_ = o.who;
        if (const auto t = throws_.find(method); t != throws_.end()) {
            if (t->second.empty()) throw 42;
            throw std::runtime_error(t->second);
        }
        if (const auto a = answers_.find(method); a != answers_.end()) return a->second;
        return Reply{};
    }

    mutable std::mutex m_;
    std::vector<std::string> calls_;
    std::map<std::string, Reply> answers_;
    std::map<std::string, std::string> throws_;
    std::map<std::string, std::chrono::milliseconds> delays_;
    std::string last_origin_;
};

}  // namespace suspd::test
