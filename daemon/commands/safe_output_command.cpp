// `suspd safe-output`: write the valve's safe voltage and exit — the unit's ExecStopPost=,
// so that even a killed daemon leaves the valve safe. It needs only what writing one AO
// channel needs (safe_output_config.hpp), resets and reconfigures nothing, and refuses
// while a daemon holds the bench (that daemon keeps the valve safe itself).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "suspd/config/safe_output_config.hpp"
#include "suspd/drivers/comedi_api.hpp"
#include "suspd/drivers/safe_write.hpp"
#include "suspd/service/instance_lock.hpp"
#include "suspd/service/loop_reporter.hpp"
#include "suspd/service/startup_checks.hpp"

namespace suspd::daemon {

void add_safe_output_command(CLI::App& app, SafeOutputArgs& a) {
    CLI::App* s = app.add_subcommand("safe-output", "Write the valve's safe voltage, then exit (ExecStopPost=)");
    s->add_option("--config", a.config, "Daemon configuration")->required();
    s->add_option("--backend", a.backend, "comedi or sim (default: the config's)")->check(CLI::IsMember({"comedi", "sim"}));
    s->add_flag("--force", a.force, "Write even while a daemon holds the bench (the card refuses it while locked)");
}

int run_safe_output_command(const SafeOutputArgs& a) {
    setup_logging();
    const config::SafeOutputConfig cfg = config::load_safe_output_config(a.config);
    for (const auto& w : cfg.warnings) spdlog::warn("{}", w);
    const std::string backend = a.backend.empty() ? cfg.backend : a.backend;
    const pid_t holder = InstanceLock::holder(instance_lock_path(cfg.socket_path));
    if (holder != 0 && !a.force) {
        spdlog::error("suspd (pid {}) is running and holds the bench; it keeps the valve safe itself. Stop it "
                      "(systemctl stop suspd: its exit writes the safe voltage), or pass --force",
                      holder);
        return kExitBadInput;
    }
    if (backend == "sim") {
        spdlog::info("simulated bench: its valve lives inside the daemon process; nothing to write");
        return kExitOk;
    }
    if (device_node_missing(cfg.channels.device)) {
        // Not success: a card whose driver is not loaded still holds its power-on output.
        // Exit 2 as `suspd run` does for the same cause; the unit's restart decision and
        // result follow the main process, so this adds a line, not a restart.
        spdlog::error("the DAQ card is missing: {} does not exist (daq.device, {}); nothing was written. If the "
                      "card is installed, load its driver (`modprobe ni_pcimio`) and run `suspd safe-output "
                      "--config {}`; a bench without a card needs `daq.backend: sim` there",
                      cfg.channels.device, a.config, a.config);
        return kExitBadInput;
    }
    drivers::SafeOutputSpec spec = drivers::safe_output_spec(cfg.channels);
    spec.force = a.force;
    const drivers::SafeWriteResult r = drivers::write_safe_voltage(drivers::real_comedi_api(), spec);
    for (const auto& w : r.warnings) spdlog::warn("{}", w);
    if (!r.ok) {
        spdlog::error("{}", r.message);
        return kExitRunFailed;
    }
    spdlog::info("{}", r.message);
    return kExitOk;
}

}  // namespace suspd::daemon
