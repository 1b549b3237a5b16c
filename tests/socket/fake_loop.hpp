// A LoopControl that records every call and answers as told: the control socket's tests
// drive the real protocol and server against it.
#pragma once
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "suspd/daemon/loop_control.hpp"

namespace suspd::test {

using daemon::Reply;

class FakeLoop : public daemon::LoopControl {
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

    // Calls so far, e.g. "arm", "controller smc", "gains_set eta=15 lambda=12", "gains_load /g.yaml".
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
    Reply arm() override { return call("arm", ""); }
    Reply disarm() override { return call("disarm", ""); }
    Reply reset() override { return call("reset", ""); }
    Reply controller(const std::string& name) override { return call("controller", " " + name); }
    Reply gains_set(const std::map<std::string, std::string>& kv) override {
        std::string args;
        for (const auto& [k, v] : kv) args += " " + k + "=" + v;
        return call("gains_set", args);
    }
    Reply gains_load(const std::string& file) override { return call("gains_load", " " + file); }
    Reply record_start(const std::string& file) override { return call("record_start", " " + file); }
    Reply record_stop() override { return call("record_stop", ""); }

private:
    Reply call(const std::string& method, const std::string& args) {
        std::lock_guard lock(m_);
        calls_.push_back(method + args);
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
};

}  // namespace suspd::test
