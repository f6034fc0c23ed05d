#include "review/output_file.hpp"

#include <fstream>
#include <stdexcept>

namespace server {

OutputFile::OutputFile(const std::filesystem::path& path) : path_(path) {
    file_ = std::fopen(path.c_str(), "wb");
    if (!file_)
        throw std::runtime_error("cannot create " + path.string());
}

OutputFile::~OutputFile() {
    if (file_)
        std::fclose(file_);
}

void OutputFile::write(std::string_view bytes) {
    std::fwrite(bytes.data(), 1, bytes.size(), file_);
}

void OutputFile::close() {
    if (!file_)
        return;
    const bool failed = std::ferror(file_) != 0;
    const bool close_failed = std::fclose(file_) != 0;
    file_ = nullptr;
    if (failed || close_failed)
        throw std::runtime_error("could not write " + path_.string());
}

void write_text_file(const std::filesystem::path& path, const std::string& text) {
    std::filesystem::path partial = path;
    partial += ".partial";
    std::ofstream out(partial, std::ios::binary);
    out << text;
    out.close();
    std::error_code ec;
    if (out)
        std::filesystem::rename(partial, path, ec);
    if (!out || ec) {
        std::filesystem::remove(partial, ec);
        throw std::runtime_error("could not write " + path.string());
    }
}

}  // namespace server
