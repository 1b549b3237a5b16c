// The page's files: index.html, app.js, app.css (daemon/web/assets/) and uPlot's two files,
// compiled into the binary at build time (embed_assets.cmake), so the installed suspd needs
// no web root. `suspd web --assets DIR` reads the page's three files from DIR instead, on
// every request (page development: edit, reload).
#pragma once
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace suspd::web {

struct Asset {
    const char* path;          // URL path: "/", "/app.js", "/vendor/uPlot.iife.min.js"
    const char* file;          // the file's name: "index.html", "app.js", ...
    const char* content_type;  // "text/html; charset=utf-8", ...
    const unsigned char* data;
    std::size_t size;
};

// Generated at build time (the build directory's embedded_assets.cpp).
std::span<const Asset> embedded_assets() noexcept;

struct AssetBody {
    std::string content_type;
    std::string body;
};

// The file served at URL `path`, or nullopt for any other path. With `dir` non-empty, a page
// file (not a vendor one) is read from dir/<file> (nullopt when unreadable).
std::optional<AssetBody> find_asset(std::string_view path, const std::string& dir);

}  // namespace suspd::web
