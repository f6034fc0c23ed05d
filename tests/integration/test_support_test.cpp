// The test support itself: a server a test started never outlives the test, even one that dies
// by an abort (as a failed ASan check ends it) before its destructors run.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "live_server.hpp"
#include "server_process.hpp"

using namespace std::chrono_literals;
using namespace testing_support;

namespace {

// Gone, or a zombie waiting for init: either way it serves nobody.
bool is_gone(pid_t pid) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string id, name, state;
    return !(stat >> id >> name >> state) || state == "Z";
}

}  // namespace

TEST(TestSupport, AServerDiesWithTheTestThatStartedItEvenByAnAbort) {
    // The scratch folder is made here, so that this process removes it: the aborting one cannot.
    const auto args = server_args();
    int fds[2];
    ASSERT_EQ(pipe(fds), 0);
    const pid_t test = fork();
    ASSERT_GE(test, 0);
    if (test == 0) {
        close(fds[0]);
        ServerProcess server(args);
        const pid_t pid = server.pid();
        (void)!write(fds[1], &pid, sizeof pid);
        std::abort();  // no destructor runs
    }
    close(fds[1]);
    pid_t server = -1;
    ASSERT_EQ(read(fds[0], &server, sizeof server), static_cast<ssize_t>(sizeof server));
    close(fds[0]);
    int status = 0;
    waitpid(test, &status, 0);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGABRT);
    bool gone = false;
    for (int k = 0; k < 100 && !(gone = is_gone(server)); ++k)
        std::this_thread::sleep_for(50ms);
    EXPECT_TRUE(gone) << "server " << server << " outlived its test";
    if (!gone)
        kill(server, SIGKILL);
}
