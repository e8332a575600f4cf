#pragma once
/// @file schema.hpp
/// @brief The results database's schema as an ordered list of migrations. PRAGMA user_version
/// holds how many have been applied; opening a database applies the rest, each in its own
/// transaction, so an old study database is upgraded in place and never rebuilt.
#include <string>
#include <vector>

namespace crater::db {

class Database;

/// Migration k (0-based) takes the schema from version k to k + 1. Append only: never edit a
/// migration that has shipped.
const std::vector<std::string>& migrations();
/// Apply every migration newer than the database's version; refuses a database newer than
/// this build.
void migrate(Database& db);

}  // namespace crater::db
