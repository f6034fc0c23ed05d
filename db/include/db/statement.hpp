#pragma once
// A prepared SQLite statement (RAII): bind by 1-based index, step, read columns, reset.
#include <cstdint>
#include <string>
#include <string_view>

#include "db/database.hpp"

struct sqlite3_stmt;

namespace db {

class Statement {
public:
    // Throws DatabaseError naming the SQL when it does not prepare.
    Statement(Database& database, std::string_view sql);
    ~Statement();
    Statement(const Statement&) = delete;
    Statement& operator=(const Statement&) = delete;

    Statement& bind(int index, std::int64_t value);
    Statement& bind(int index, double value);
    Statement& bind(int index, std::string_view text);
    Statement& bind_blob(int index, std::string_view bytes);
    Statement& bind_null(int index);

    // True while there is a row to read; false when done. Throws on an error.
    bool step();
    // Steps a statement that returns no rows, then resets it for the next bindings.
    void run();
    void reset();

    std::int64_t int64(int column) const;
    double real(int column) const;
    std::string text(int column) const;
    std::string blob(int column) const;
    bool is_null(int column) const;

private:
    Database& database_;
    sqlite3_stmt* statement_ = nullptr;
};

}  // namespace db
