#include "io/checkpoint.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"

namespace crater {

namespace {
// Format 5: the particles carry their smoothing length h (graded targets); format 4 added
// visc_factor (the viscosity switch) and the initial profile's per-bin reach (the column
// deposit's edge); format 3 the profile of every check.
constexpr char kMagic[8] = {'C', 'R', 'T', 'R', 'C', 'K', 'P', '5'};
constexpr uint64_t kEndMarker = 0x454e44434b50ULL;
}  // namespace

void saveCheckpoint(const std::string& file, const CheckpointOwner& owner,
                    const std::function<void(BinaryWriter&)>& state) {
  std::ostringstream buf(std::ios::binary);
  BinaryWriter w(buf);
  buf.write(kMagic, 8);
  w.put(owner.commit);
  w.put(owner.scene_key);
  state(w);
  w.put(kEndMarker);
  writeFileAtomic(file, buf.str());
}

CheckpointOwner checkpointOwner(const std::string& file) {
  CheckpointOwner o;
  std::ifstream in(file, std::ios::binary);
  char magic[8];
  if (!in || !in.read(magic, 8) || !std::equal(magic, magic + 8, kMagic)) return o;
  try {
    BinaryReader r(in);
    r.get(o.commit);
    r.get(o.scene_key);
  } catch (const std::exception&) {
    return CheckpointOwner{};
  }
  return o;
}

bool loadCheckpoint(const std::string& file, const CheckpointOwner& owner,
                    const std::function<void(BinaryReader&)>& state) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return false;
  char magic[8];
  in.read(magic, 8);
  if (!in || !std::equal(magic, magic + 8, kMagic)) return false;
  BinaryReader r(in);
  std::string commit, key;
  r.get(commit);
  r.get(key);
  if (commit != owner.commit || key != owner.scene_key) return false;
  state(r);
  uint64_t end = 0;
  r.get(end);
  if (end != kEndMarker) throw std::runtime_error("checkpoint " + file + ": corrupt (no end marker)");
  return true;
}

}  // namespace crater
