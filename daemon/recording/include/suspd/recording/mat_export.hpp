// A recording as a MATLAB MAT file (version 5, what MATLAB's `load` and scipy.io.loadmat
// read), written with libmatio: one struct variable `rec` (docs/recording.md, "Exports").
//
// MAT v5 has no way to write a variable in pieces (matio's Mat_VarWriteAppend is for v7.3,
// HDF5, which scipy does not read), so the ticks are gathered column by column in memory
// and written with one Mat_VarWrite: mat_bytes_per_tick() (189) bytes a tick, about 680 MB
// for an hour at 1 kHz; a v5 variable stays below 2 GiB: mat_max_ticks() (3 h at 1 kHz).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "suspd/recording/recording.hpp"

namespace suspd::daemon {

// Memory (and MAT bytes) a tick takes: `t` and every field as its MAT class (float32
// fields widened to double).
std::size_t mat_bytes_per_tick() noexcept;
// The most ticks one MAT v5 variable holds (it must stay below 2 GiB, MATLAB's limit).
std::uint64_t mat_max_ticks() noexcept;

struct MatExportOptions {
    bool compress = false;           // zlib (MAT v5's compressed elements): smaller, much slower
    std::uint64_t reserve_ticks = 0; // a guess of the ticks to come (e.g. file size / file_tick_bytes()): one allocation
};

struct MatExportResult {
    std::uint64_t ticks = 0;              // ticks read (and written, when export_mat succeeded)
    std::vector<ExportedEvent> events;    // the events read, with their times
    std::string error;                    // why the file was not written
};

// Reads the remaining blocks of `reader` and writes `path` (created or truncated) as a MAT
// v5 file holding `rec`. False with result.error when it could not (out of memory, too many
// ticks, a write that failed; the file is then incomplete and the caller's to remove).
// result.ticks and result.events are filled in either case; reader.status() tells whether
// the recording was damaged.
bool export_mat(RecordingReader& reader, const std::string& path, MatExportResult& result,
                const MatExportOptions& options = {});

// `s` as valid UTF-8 of Basic Multilingual Plane characters only (what a MAT char array
// holds): each invalid byte, and each character above U+FFFF, becomes U+FFFD. chars: how
// many characters the result has.
std::string mat_safe_utf8(std::string_view s, std::size_t& chars);

}  // namespace suspd::daemon
