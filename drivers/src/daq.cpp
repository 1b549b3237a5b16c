#include "suspd/drivers/daq.hpp"

namespace suspd::drivers {

const char* to_string(Status s) noexcept {
    switch (s) {
        case Status::Ok: return "ok";
        case Status::ReadError: return "read_error";
        case Status::Timeout: return "timeout";
        case Status::WriteError: return "write_error";
        case Status::NotOpen: return "not_open";
    }
    return "unknown";
}

const std::vector<std::string>& Daq::warnings() const noexcept {
    static const std::vector<std::string> none;
    return none;
}

}  // namespace suspd::drivers
