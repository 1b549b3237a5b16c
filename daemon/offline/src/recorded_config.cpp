#include "suspd/offline/recorded_config.hpp"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <system_error>

namespace suspd::daemon {

namespace {

// The text in a private temporary file (mkstemps), removed on scope exit.
class TempText {
public:
    explicit TempText(const std::string& text) {
        std::string tmpl = (std::filesystem::temp_directory_path() / "suspd-recorded-XXXXXX.yaml").string();
        const int fd = ::mkstemps(tmpl.data(), 5);
        if (fd < 0) throw config::ConfigError("cannot create a temporary file for the recording's config");
        path_ = tmpl;
        std::size_t off = 0;
        while (off < text.size()) {
            const ssize_t n = ::write(fd, text.data() + off, text.size() - off);
            if (n <= 0) {
                ::close(fd);
                ::unlink(path_.c_str());  // no destructor runs for a throwing constructor
                throw config::ConfigError("cannot write a temporary file for the recording's config");
            }
            off += static_cast<std::size_t>(n);
        }
        ::close(fd);
    }
    ~TempText() {
        std::error_code ec;
        std::filesystem::remove(path_, ec);
    }
    TempText(const TempText&) = delete;
    TempText& operator=(const TempText&) = delete;
    const std::string& path() const { return path_; }
    // The loader's message with the temporary file's name replaced.
    config::ConfigError reworded(const std::exception& e) const {
        const std::string as = "(the recording's config)";
        std::string out = e.what();
        for (std::size_t at = out.find(path_); at != std::string::npos; at = out.find(path_, at + as.size()))
            out.replace(at, path_.size(), as);
        return config::ConfigError(out);
    }

private:
    std::string path_;
};

}  // namespace

config::DaemonConfig load_recorded_config(const std::string& text, const std::vector<config::Override>& sets) {
    std::string stripped;
    try {
        YAML::Node root = YAML::Load(text);
        if (root.IsMap()) {
            root.remove("gains_file");
            root.remove("extends");
            // Resolved against the bench PC's files, which a replay need not have: a replay
            // never simulates the plant (the recording holds what was measured).
            if (root["sim"] && root["sim"].IsMap()) root["sim"].remove("plant_file");
        }
        YAML::Emitter em;
        em << root;
        stripped = std::string(em.c_str()) + "\n";
    } catch (const YAML::Exception& e) {
        throw config::ConfigError(std::string("(the recording's config): not YAML: ") + e.what());
    }
    TempText tmp(stripped);
    try {
        return config::load_daemon_config(tmp.path(), sets);
    } catch (const config::ConfigError& e) {
        throw tmp.reworded(e);
    }
}

config::Scenario load_recorded_scenario(const std::string& text, const config::ScenarioOptions& opt) {
    // The header's sets hold the plant in force exactly; the scenario's plant_file: would
    // resolve against the temporary file's directory.
    std::string stripped = text;
    try {
        YAML::Node root = YAML::Load(text);
        if (root.IsMap() && root["plant_file"]) {
            root.remove("plant_file");
            YAML::Emitter em;
            em << root;
            stripped = std::string(em.c_str()) + "\n";
        }
    } catch (const YAML::Exception&) {  // the loader reports it, with its line
    }
    TempText tmp(stripped);
    try {
        return config::load_scenario(tmp.path(), opt);
    } catch (const config::ConfigError& e) {
        throw tmp.reworded(e);
    }
}

}  // namespace suspd::daemon
