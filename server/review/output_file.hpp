#pragma once
// A file that a review writes from start to end (trajectories.csv, .mcap): created or refused at
// once, and closed with a check, so that a full disk is an error rather than a short file.
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

namespace server {

class OutputFile {
public:
    // Throws std::runtime_error naming the path when it cannot be created.
    explicit OutputFile(const std::filesystem::path& path);
    ~OutputFile();
    OutputFile(const OutputFile&) = delete;
    OutputFile& operator=(const OutputFile&) = delete;

    void write(std::string_view bytes);
    // Flushes and closes; throws when the disk refused any of it.
    void close();

private:
    std::FILE* file_ = nullptr;
    std::filesystem::path path_;
};

// Writes text to `path` through a temporary file beside it and a rename, so that a reader sees the
// old file or the whole new one, never a part (throws naming the path on failure).
void write_text_file(const std::filesystem::path& path, const std::string& text);

}  // namespace server
