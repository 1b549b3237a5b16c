// A unique scratch file path for a test, removed when the test ends; whole-file byte helpers.
#pragma once
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <vector>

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

// The file's bytes (empty if it cannot be read).
inline std::vector<unsigned char> read_bytes(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// Replaces the file by the first n bytes of `bytes`. A new file rather than a truncated
// one: ext4 flushes a file truncated and rewritten at close (auto_da_alloc), which makes a
// loop over thousands of variants wait on the disk.
inline void write_bytes(const std::string& path, const std::vector<unsigned char>& bytes, std::size_t n) {
    std::error_code ec;
    std::filesystem::remove(path, ec);
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(n));
}

}  // namespace suspd::test
