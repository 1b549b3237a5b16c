#include "suspd/web/event_fanout.hpp"

#include <algorithm>

namespace suspd::web {

std::string sse_text(const SseEvent& e) {
    std::string out = "event: " + e.name + "\n";
    const std::string& d = e.data ? *e.data : std::string();
    std::size_t start = 0;
    for (;;) {
        const std::size_t nl = d.find('\n', start);
        out += "data: ";
        out.append(d, start, nl == std::string::npos ? std::string::npos : nl - start);
        out += "\n";
        if (nl == std::string::npos) break;
        start = nl + 1;
    }
    out += "\n";
    return out;
}

EventFanout::EventFanout(std::size_t max_pages, std::size_t queue_events)
    : max_pages_(max_pages), queue_events_(std::max<std::size_t>(queue_events, 1)) {}

std::shared_ptr<EventFanout::Page> EventFanout::open() {
    std::lock_guard lock(mutex_);
    if (closed_ || pages_.size() >= max_pages_) return nullptr;
    std::shared_ptr<Page> p(new Page(*this));
    for (const auto& [name, e] : sticky_) p->queue_.push_back(e);
    pages_.push_back(p.get());
    return p;
}

EventFanout::Page::~Page() { owner_.leave(this); }

void EventFanout::leave(Page* p) {
    std::lock_guard lock(mutex_);
    std::erase(pages_, p);
}

void EventFanout::publish(const std::string& name, std::string data, bool sticky) {
    SseEvent e{name, std::make_shared<const std::string>(std::move(data))};
    std::lock_guard lock(mutex_);
    if (closed_) return;
    if (sticky) sticky_[name] = e;
    for (Page* p : pages_) {
        if (p->queue_.size() >= queue_events_) {
            p->queue_.pop_front();
            ++p->dropped_;
        }
        p->queue_.push_back(e);
        p->cv_.notify_one();
    }
}

void EventFanout::close() {
    std::lock_guard lock(mutex_);
    closed_ = true;
    for (Page* p : pages_) p->cv_.notify_all();
}

std::size_t EventFanout::pages() const {
    std::lock_guard lock(mutex_);
    return pages_.size();
}

std::optional<std::vector<SseEvent>> EventFanout::Page::take(std::chrono::milliseconds wait) {
    std::unique_lock lock(owner_.mutex_);
    cv_.wait_for(lock, wait, [&] { return owner_.closed_ || !queue_.empty(); });
    if (owner_.closed_) return std::nullopt;
    std::vector<SseEvent> out(std::make_move_iterator(queue_.begin()), std::make_move_iterator(queue_.end()));
    queue_.clear();
    return out;
}

std::uint64_t EventFanout::Page::dropped() const {
    std::lock_guard lock(owner_.mutex_);
    return dropped_;
}

}  // namespace suspd::web
