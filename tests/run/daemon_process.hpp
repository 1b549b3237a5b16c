// The daemon as a process for the process tests: spawn, wait for its words, read what it wrote.
#pragma once
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>
#include "suspd/protocol/control_client.hpp"
#include "suspd/protocol/control_protocol.hpp"
#include "suspd/recording/recording.hpp"

extern char** environ;

namespace suspd::test_process {

namespace fs = std::filesystem;

// Starts `args` with stdout and stderr into `log`, `env` added to the environment;
// returns the pid.
inline pid_t spawn(std::vector<std::string> args, const std::string& log, std::vector<std::string> env = {}) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<char*> envp;
    for (char** e = environ; *e != nullptr; ++e) envp.push_back(*e);
    for (auto& e : env) envp.push_back(e.data());
    envp.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&fa);
    REQUIRE(rc == 0);
    return pid;
}

struct Daemon {
    pid_t pid = -1;
    std::string log;

    static fs::path dir() {
        const auto d = fs::temp_directory_path() / ("suspd-proc-" + std::to_string(::getpid()));
        fs::create_directories(d);
        return d;
    }

    // `suspd run` on config/sim.yaml (or `config`), its socket in dir(); `prefix` runs it
    // under another program (setpriv, prlimit), `env` adds to its environment.
    struct Options {
        std::string config = std::string(SUSPD_SOURCE_DIR) + "/config/sim.yaml";
        std::vector<std::string> prefix, env;
    };
    Daemon(const std::string& name, std::vector<std::string> extra) : Daemon(name, std::move(extra), Options{}) {}
    Daemon(const std::string& name, std::vector<std::string> extra, Options o) {
        log = (dir() / (name + ".log")).string();
        std::vector<std::string> args = std::move(o.prefix);
        for (std::string a : {std::string(SUSPD_BIN), std::string("run"), std::string("--config"), o.config,
                              std::string("--set"), "socket.path=" + (dir() / (name + ".sock")).string(),
                              std::string("--set"), std::string("channels.zero_samples=100")})
            args.push_back(std::move(a));
        args.insert(args.end(), extra.begin(), extra.end());
        pid = spawn(std::move(args), log, std::move(o.env));
    }

    std::string log_text() const {
        std::ifstream in(log);
        std::stringstream s;
        s << in.rdbuf();
        return s.str();
    }

    // Waits for a line matching `re` in the log (the daemon's own words).
    bool wait_log(const std::string& re, double seconds = 20) const {
        const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
        const std::regex r(re);
        while (std::chrono::steady_clock::now() < end) {
            if (std::regex_search(log_text(), r)) return true;
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        return false;
    }

    int wait_exit() {
        int st = 0;
        REQUIRE(::waitpid(pid, &st, 0) == pid);
        pid = -1;
        return st;
    }

    ~Daemon() {
        if (pid > 0) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, nullptr, 0);
        }
    }
};

struct Read {
    std::vector<daemon::TickRecord> ticks;
    std::vector<daemon::EventRecord> events;
    daemon::ReadStatus status;
};
inline Read read_recording(const std::string& path) {
    daemon::RecordingReader rd;
    REQUIRE(rd.open(path));
    Read out;
    out.status = rd.for_each([&](const daemon::TickRecord& r) { out.ticks.push_back(r); },
                             [&](const daemon::EventRecord& e) { out.events.push_back(e); });
    return out;
}

inline nlohmann::json read_json(const std::string& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
}

}  // namespace suspd::test_process

// The log of a finished command.
inline std::string read_text(const std::string& path) {
    std::ifstream in(path);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
