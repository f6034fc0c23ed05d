#include "db/schema.hpp"
#include "db/statement.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include "scratch.hpp"

namespace {

std::filesystem::path temp_db(const char* name) {
    auto path = testing_support::scratch_dir() / (std::string(name) + ".db");
    std::filesystem::remove(path);
    return path;
}

}  // namespace

TEST(Schema, NewDatabaseIsBroughtToTheCurrentVersion) {
    db::Database database(":memory:");
    EXPECT_EQ(database.user_version(), 0);
    db::migrate(database);
    EXPECT_EQ(database.user_version(), db::current_schema_version());
    EXPECT_NO_THROW(database.execute("SELECT id, seed, build_id FROM sessions"));
}

TEST(Schema, MigratingTwiceChangesNothing) {
    const auto path = temp_db("twice");
    {
        db::Database database(path.string());
        db::migrate(database);
        database.execute(
            "INSERT INTO sessions (mission_name, scenario_json, seed, build_id, tick_hz, "
            "started_at) VALUES ('m', '{}', 1, 'b', 30, 'now')");
    }
    db::Database reopened(path.string());
    db::migrate(reopened);
    EXPECT_EQ(reopened.user_version(), db::current_schema_version());
    std::filesystem::remove(path);
}

TEST(Schema, NewerDatabaseIsRefusedWithAClearMessage) {
    db::Database database(":memory:");
    database.set_user_version(db::current_schema_version() + 1);
    try {
        db::migrate(database);
        FAIL() << "a newer schema was accepted";
    } catch (const db::DatabaseError& e) {
        EXPECT_NE(std::string(e.what()).find("newer than this build"), std::string::npos);
    }
    EXPECT_EQ(database.user_version(), db::current_schema_version() + 1);
}

TEST(Schema, UnopenablePathNamesThePath) {
    try {
        db::Database database("/nonexistent-dir/x/y.db");
        FAIL();
    } catch (const db::DatabaseError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x/y.db"), std::string::npos);
    }
}

TEST(Schema, AVersionOneDatabaseIsMigratedAndKeepsItsSessions) {
    const auto path = temp_db("v1");
    {
        db::Database database(path.string());
        db::migrate_to(database, 1);
        database.execute(
            "INSERT INTO sessions (mission_name, scenario_json, seed, build_id, tick_hz, "
            "started_at) VALUES ('old', '{}', 5, 'b', 30, 'then')");
        database.execute(
            "INSERT INTO commands (session_id, tick, seq, client, d_speed, d_zones, d_angle_deg) "
            "VALUES (1, 3, 0, '1 ana', 0, 0, 5)");
    }
    db::Database reopened(path.string());
    EXPECT_EQ(reopened.user_version(), 1);
    db::migrate(reopened);
    EXPECT_EQ(reopened.user_version(), 5);
    db::Statement row(reopened, "SELECT mission_name, seed, robots, model FROM sessions");
    ASSERT_TRUE(row.step());
    EXPECT_EQ(row.text(0), "old");
    EXPECT_EQ(row.int64(1), 5);
    EXPECT_EQ(row.int64(2), 0);
    EXPECT_EQ(row.int64(3), 1);  // recorded before solid robots: simulation model 1
    EXPECT_NO_THROW(reopened.execute("SELECT session_id, every, json FROM series"));
    EXPECT_NO_THROW(reopened.execute("SELECT id, link_token FROM studies"));
    EXPECT_NO_THROW(reopened.execute("SELECT session_id, state FROM study_trials"));
    db::Statement command(reopened, "SELECT d_angle_deg, group_name IS NULL FROM commands");
    ASSERT_TRUE(command.step());
    EXPECT_EQ(command.real(0), 5);
    EXPECT_EQ(command.int64(1), 1) << "an older command was to every group";
    std::filesystem::remove(path);
}
