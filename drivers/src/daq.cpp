#include "suspd/drivers/daq.hpp"

namespace suspd::drivers {

const char* to_string(Status s) noexcept {
    switch (s) {
        case Status::Ok: return "ok";
        case Status::ReadError: return "read_error";
        case Status::ShortRead: return "short_read";
        case Status::WriteError: return "write_error";
        case Status::NotOpen: return "not_open";
    }
    return "unknown";
}

}  // namespace suspd::drivers
