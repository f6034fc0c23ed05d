#include "static_files.hpp"

#include <gtest/gtest.h>

#include <fstream>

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

TEST(PercentDecode, DecodesAndRejects) {
    EXPECT_EQ(server::percent_decode("/a%20b"), "/a b");
    EXPECT_FALSE(server::percent_decode("/a%2"));
    EXPECT_FALSE(server::percent_decode("/a%g0"));
    EXPECT_FALSE(server::percent_decode("/a%00"));
}
