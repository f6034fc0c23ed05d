#include "live/transport/static_files.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "live/transport/request_target.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;

class StaticFiles : public ::testing::Test {
protected:
    void SetUp() override {
        base_ = testing_support::scratch_dir() / "static";
        fs::remove_all(base_);
        fs::create_directories(base_ / "web" / "js");
        std::ofstream(base_ / "web" / "index.html") << "<html>";
        std::ofstream(base_ / "web" / "js" / "app.js") << "1";
        std::ofstream(base_ / "secret.txt") << "secret";
        fs::create_symlink(base_ / "secret.txt", base_ / "web" / "link.txt");
    }
    void TearDown() override { fs::remove_all(base_); }
    fs::path root() const { return base_ / "web"; }
    fs::path base_;
};

TEST_F(StaticFiles, RootAndFilesResolve) {
    EXPECT_EQ(server::resolve_static_file(root(), "/")->filename(), "index.html");
    EXPECT_EQ(server::resolve_static_file(root(), "/js/app.js?v=2")->filename(), "app.js");
    EXPECT_FALSE(server::resolve_static_file(root(), "/js/")) << "a folder without index.html";
    EXPECT_FALSE(server::resolve_static_file(root(), "/missing.js"));
}

TEST_F(StaticFiles, TraversalIsRefused) {
    for (const char* target :
         {"/../secret.txt", "/js/../../secret.txt", "/%2e%2e/secret.txt", "/%2E%2E%2Fsecret.txt",
          "/..%5csecret.txt", "/link.txt", "//etc/passwd", "///etc/passwd", "/%00index.html",
          "/%zz", "relative", ""}) {
        EXPECT_FALSE(server::resolve_static_file(root(), target)) << target;
    }
}

TEST_F(StaticFiles, ContentTypes) {
    EXPECT_EQ(server::content_type_for("a.html"), "text/html; charset=utf-8");
    EXPECT_EQ(server::content_type_for("a.js"), "text/javascript; charset=utf-8");
    EXPECT_EQ(server::content_type_for("a.svg"), "image/svg+xml");
    EXPECT_EQ(server::content_type_for("a.bin"), "application/octet-stream");
}

TEST(RequestTarget, DecodesThePathAndRejectsWhatIsNotATarget) {
    EXPECT_EQ(server::RequestTarget::parse("/a%20b")->path(), "/a b");
    EXPECT_EQ(server::RequestTarget::parse("/a?x=1")->path(), "/a");
    EXPECT_FALSE(server::RequestTarget::parse("/a%2"));
    EXPECT_FALSE(server::RequestTarget::parse("/a%g0"));
    EXPECT_FALSE(server::RequestTarget::parse("/a%00"));
    EXPECT_FALSE(server::RequestTarget::parse("a/b"));
    EXPECT_FALSE(server::RequestTarget::parse("/a b"));
    EXPECT_FALSE(server::RequestTarget::parse("http://host/a"));
    EXPECT_EQ(server::path_of("/api/sessions?limit=5"), "/api/sessions");
    EXPECT_EQ(server::path_of("/bad%zz"), "");
}

TEST(RequestTarget, QueryValuesAreDecodedAndTheFirstOneCounts) {
    const auto target = server::RequestTarget::parse("/x?every=30&name=a%20b&every=7&flag");
    EXPECT_EQ(target->query_value("every"), "30");
    EXPECT_EQ(target->query_value("name"), "a b");
    EXPECT_FALSE(target->query_value("flag"));
    EXPECT_FALSE(target->query_value("missing"));
    EXPECT_FALSE(server::RequestTarget::parse("/x")->query_value("every"));
}
