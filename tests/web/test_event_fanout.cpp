// The pages' event streams: a page that does not read loses its own oldest events and no
// other page notices; sticky events greet a new page; at most max_pages streams.
#include <catch2/catch.hpp>

#include "suspd/web/event_fanout.hpp"

using namespace suspd::web;
using namespace std::chrono_literals;

TEST_CASE("web/fanout: a stalled page loses its oldest events, the others get every one") {
    EventFanout f(8, 16);
    auto fast = f.open();
    auto stalled = f.open();
    REQUIRE(fast);
    REQUIRE(stalled);
    std::vector<std::string> got;
    for (int i = 0; i < 100; ++i) {
        f.publish("frame", std::to_string(i));
        if (i % 4 == 3) {  // the fast page reads every few events, the stalled one never
            const auto batch = fast->take(0ms);
            for (const auto& e : *batch) got.push_back(*e.data);
        }
    }
    REQUIRE(got.size() == 100);
    for (int i = 0; i < 100; ++i) CHECK(got[static_cast<std::size_t>(i)] == std::to_string(i));
    CHECK(fast->dropped() == 0);
    const auto late = *stalled->take(0ms);
    REQUIRE(late.size() == 16);
    CHECK(*late.front().data == "84");  // the newest 16 kept
    CHECK(*late.back().data == "99");
    CHECK(stalled->dropped() == 84);
}

TEST_CASE("web/fanout: sticky events greet a new page, newest of each name") {
    EventFanout f(8, 16);
    f.publish("link", "{\"connected\":false}", true);
    f.publish("status", "{\"tick\":1}", true);
    f.publish("status", "{\"tick\":2}", true);
    f.publish("frame", "{}");  // not sticky: nobody was listening
    auto p = f.open();
    const auto e = *p->take(0ms);
    REQUIRE(e.size() == 2);
    CHECK(e[0].name == "link");
    CHECK(e[1].name == "status");
    CHECK(*e[1].data == "{\"tick\":2}");
}

TEST_CASE("web/fanout: at most max_pages streams; a closed page frees its place") {
    EventFanout f(2, 4);
    auto a = f.open();
    auto b = f.open();
    CHECK(f.open() == nullptr);
    CHECK(f.pages() == 2);
    a.reset();
    CHECK(f.pages() == 1);
    auto c = f.open();
    CHECK(c != nullptr);
    f.close();
    CHECK_FALSE(c->take(1000ms).has_value());  // close ends the wait at once
    CHECK(f.open() == nullptr);
}

TEST_CASE("web/fanout: take waits for an event") {
    EventFanout f;
    auto p = f.open();
    CHECK(p->take(10ms)->empty());
    std::thread t([&] {
        std::this_thread::sleep_for(20ms);
        f.publish("stats", "{}");
    });
    const auto start = std::chrono::steady_clock::now();
    const auto e = p->take(5000ms);
    t.join();
    CHECK(std::chrono::steady_clock::now() - start < 4000ms);
    REQUIRE(e->size() == 1);
    CHECK((*e)[0].name == "stats");
}

TEST_CASE("web/fanout: the event-stream wire format") {
    CHECK(sse_text({"frame", std::make_shared<const std::string>("{\"a\":1}")}) == "event: frame\ndata: {\"a\":1}\n\n");
    CHECK(sse_text({"gap", std::make_shared<const std::string>("a\nb")}) == "event: gap\ndata: a\ndata: b\n\n");
}
