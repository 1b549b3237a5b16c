// The pages' event streams (GET /api/events): one publisher (the daemon link), up to
// max_pages readers, each with its own bounded queue. A page that falls behind loses its
// oldest events (counted; the stream says so in an SSE comment) and never slows
// the publisher or another page: publish() only appends to queues, the slow page's own
// HTTP thread is the one that waits on its socket.
//
// "Sticky" events (link, status) are also kept as the latest of their name, and a page
// opened later receives them first, so it shows the daemon's state at once.
#pragma once
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace suspd::web {

struct SseEvent {
    std::string name;  // "frame", "stats", "gap", "status", "link"
    std::shared_ptr<const std::string> data;  // one JSON text, shared by every page's queue
};

// One event in the text/event-stream wire format: "event: NAME\ndata: ...\n\n" (a newline
// inside data, which JSON lines never hold, would start another data: line).
std::string sse_text(const SseEvent& e);

class EventFanout {
public:
    explicit EventFanout(std::size_t max_pages = 8, std::size_t queue_events = 512);

    class Page {
    public:
        // Waits up to `wait` for events; returns those queued (maybe none), or nullopt once the
        // fan-out is closed.
        std::optional<std::vector<SseEvent>> take(std::chrono::milliseconds wait);
        // Events this page lost because it did not keep up.
        std::uint64_t dropped() const;
        ~Page();

    private:
        friend class EventFanout;
        explicit Page(EventFanout& owner) : owner_(owner) {}
        EventFanout& owner_;
        std::deque<SseEvent> queue_;  // guarded by owner_.mutex_
        std::uint64_t dropped_ = 0;
        std::condition_variable cv_;
    };

    // A new page's stream, with the sticky events queued; nullptr when max_pages are open
    // or the fan-out is closed. The page leaves when the pointer is released.
    std::shared_ptr<Page> open();
    void publish(const std::string& name, std::string data, bool sticky = false);
    // Ends every stream (take() returns nullopt) and refuses new ones: shutting down.
    void close();

    std::size_t pages() const;
    std::size_t max_pages() const { return max_pages_; }

private:
    void leave(Page* p);

    const std::size_t max_pages_, queue_events_;
    mutable std::mutex mutex_;
    std::vector<Page*> pages_;
    std::map<std::string, SseEvent> sticky_;
    bool closed_ = false;
};

}  // namespace suspd::web
