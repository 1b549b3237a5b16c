// A unique scratch file path for a test, removed when the test ends.
#pragma once
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <string>
#include <system_error>

namespace suspd::test {

struct TempFile {
    std::string path;
    explicit TempFile(const std::string& stem) {
        static std::atomic<int> serial{0};
        path = (std::filesystem::temp_directory_path() /
                ("suspd-test-" + std::to_string(::getpid()) + "-" + stem + "-" + std::to_string(serial++)))
                   .string();
        std::error_code ec;
        std::filesystem::remove(path, ec);
    }
    ~TempFile() {
        std::error_code ec;
        std::filesystem::remove(path, ec);
    }
    TempFile(const TempFile&) = delete;
    TempFile& operator=(const TempFile&) = delete;
};

}  // namespace suspd::test
