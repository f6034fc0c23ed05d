#include "scratch.hpp"

#include <stdlib.h>

#include <atomic>
#include <stdexcept>

namespace testing_support {
namespace {

// Made on first use, removed by its destructor when the process exits normally.
class ScratchFolder {
public:
    ScratchFolder() {
        std::string pattern = (std::filesystem::temp_directory_path() / "swarmpilot-test-XXXXXX");
        if (!mkdtemp(pattern.data()))
            throw std::runtime_error("cannot make a scratch folder from " + pattern);
        path_ = pattern;
    }
    ~ScratchFolder() {
        std::error_code ignored;
        std::filesystem::remove_all(path_, ignored);
    }
    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

}  // namespace

const std::filesystem::path& scratch_dir() {
    static const ScratchFolder folder;
    return folder.path();
}

std::filesystem::path scratch_path(const std::string& tag, const std::string& suffix) {
    static std::atomic<int> counter{0};
    return scratch_dir() / (tag + "-" + std::to_string(counter++) + suffix);
}

}  // namespace testing_support
