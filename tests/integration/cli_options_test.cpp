// The command line as a careless user meets it: numbers that would wrap, a port out of range, an
// option after its subcommand, an unknown command. Each is refused with the option, the range and
// the value named, and nothing is written.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>

#include "live_server.hpp"
#include "server_process.hpp"

using namespace testing_support;

namespace {

CommandResult run_shell(const std::string& command) {
    CommandResult result;
    FILE* pipe = popen(command.c_str(), "r");
    char chunk[4096];
    for (std::size_t n; pipe && (n = fread(chunk, 1, sizeof chunk, pipe)) > 0;)
        result.output.append(chunk, n);
    result.exit_code = pipe ? WEXITSTATUS(pclose(pipe)) : -1;
    return result;
}

void expect_refused(const std::string& args, const std::string& message) {
    const auto r = run_swarmpilot(args);
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_NE(r.output.find(message), std::string::npos) << args << "\n" << r.output;
}

}  // namespace

TEST(CliOptions, NegativeAndHugeNumbersAreRefusedNotWrapped) {
    const auto out = fresh_temp_dir("wrap") + "/out";
    const std::string run = "run --scenario zigzag --out " + out + " ";
    expect_refused(run + "--ticks -5",
                   "--ticks: must be a whole number in [1, 1000000000], got -5");
    expect_refused(run + "--ticks 99999999999999999999",
                   "--ticks: must be a whole number in [1, 1000000000], got 99999999999999999999");
    expect_refused(run + "--until-goal --max-ticks -1",
                   "--max-ticks: must be a whole number in [1, 1000000000], got -1");
    expect_refused(run + "--ticks 5 --seed -1",
                   "--seed: must be a whole number in [0, 9007199254740991], got -1");
    expect_refused(run + "--ticks 5 --csv-every 0",
                   "--csv-every: must be a whole number in [1, 1000000], got 0");
    expect_refused(run + "--ticks 2.5",
                   "--ticks: must be a whole number in [1, 1000000000], got 2.5");
    EXPECT_FALSE(std::filesystem::exists(out)) << "a refused run wrote nothing";
    // The largest seed a scenario file may hold is taken here too.
    const auto ok = run_swarmpilot(run + "--ticks 3 --seed 9007199254740991");
    EXPECT_EQ(ok.exit_code, 0) << ok.output;
}

TEST(CliOptions, APortOutOfRangeIsNamedWithTheRange) {
    expect_refused("serve --port 99999", "--port: must be a whole number in [0, 65535], got 99999");
    expect_refused("serve --port -1", "--port: must be a whole number in [0, 65535], got -1");
}

// Hosts as users write them: a name, an IPv6 literal with or without brackets.
TEST(CliOptions, TheHostMayBeLocalhostOrAnIpv6Literal) {
    for (const std::string host : {"localhost", "::1", "[::1]"}) {
        ServerProcess server(server_args({"--host", host}));
        const std::string url = (host == "localhost" ? "http://localhost:" : "http://[::1]:") +
                                std::to_string(server.port()) + "/";
        EXPECT_NE(server.output().find("console: " + url), std::string::npos) << server.output();
        EXPECT_EQ(run_shell("curl -sf -g " + url + "healthz").output, "ok\n") << host;
    }
    expect_refused("serve --host no-such-host.invalid",
                   "invalid --host 'no-such-host.invalid': neither an IP address nor a name this "
                   "machine resolves");
}

TEST(CliOptions, OriginsAndSizesAreChecked) {
    expect_refused("serve --allow-origin notaurl",
                   "--allow-origin: must be an origin as a browser sends it, http(s)://HOST[:PORT] "
                   "with no path (such as http://console.example:8080), got 'notaurl'");
    expect_refused("serve --allow-origin http://console.example:8080/page",
                   "got 'http://console.example:8080/page'");
    expect_refused("serve --allow-origin ftp://console.example",
                   "--allow-origin: must be an origin");
    expect_refused("serve --max-db-size -5",
                   "--max-db-size: must be a size of 0 or more, such as 500MB or 2GiB, got -5");
    expect_refused("run --threads 0", "--threads: must be a whole number in [1, 64], got 0");
}

TEST(CliOptions, SessionsTakesTheStoreAfterItsSubcommandToo) {
    const auto db = fresh_temp_dir("fallthrough") + "/none.db";
    // The store is looked for where --db says, whichever side of `list` it stands.
    expect_refused("sessions list --db " + db, "no session store at " + db);
    expect_refused("sessions --db " + db + " list", "no session store at " + db);
}

TEST(CliOptions, AnUnknownCommandIsNamedWithTheKnownOnes) {
    expect_refused("frobnicate",
                   "unknown command 'frobnicate'; the commands are serve, edge, run, fuzzy, lab, "
                   "sessions");
    const std::string subcommands =
        "; the subcommands are list, show, export, verify, measures, prune, backup (swarmpilot "
        "sessions "
        "--help)";
    expect_refused("sessions frobnicate",
                   "swarmpilot sessions: unknown subcommand 'frobnicate'" + subcommands);
    expect_refused("sessions", "swarmpilot sessions needs a subcommand" + subcommands);
    expect_refused("sessions --db x.db", "swarmpilot sessions needs a subcommand" + subcommands);
}
