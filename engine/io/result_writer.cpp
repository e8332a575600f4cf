#include "io/result_writer.hpp"

#include <filesystem>

#include "io/atomic_file.hpp"

namespace crater {

void writeRunOutputs(const std::string& dir, const RunResult& result, const NamedTables& tables) {
  const std::filesystem::path out(dir);
  for (const auto& [name, table] : tables) writeFileAtomic((out / name).string(), table.text());
  writeFileAtomic((out / "result.json").string(), result.toJson().dump(2) + "\n");
}

}  // namespace crater
