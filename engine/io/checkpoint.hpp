#pragma once
/// @file checkpoint.hpp
/// @brief The checkpoint file's frame: a magic tag, the engine build and the canonical scene
/// it belongs to, the run's state (written and read by the run through a callback), an end
/// marker. Written atomically, so a kill at any moment leaves the last complete checkpoint.
#include <functional>
#include <string>

#include "util/binary_io.hpp"

namespace crater {

/// Who a checkpoint belongs to: a resumed run must be the same build on the same scene.
struct CheckpointOwner {
  std::string commit;     ///< engine build
  std::string scene_key;  ///< canonical scene text
};

/// Who a checkpoint file belongs to (empty fields: no file, or not a checkpoint).
CheckpointOwner checkpointOwner(const std::string& file);

void saveCheckpoint(const std::string& file, const CheckpointOwner& owner,
                    const std::function<void(BinaryWriter&)>& state);
/// Reads the state when the file is a checkpoint of `owner`; false (nothing read) when it is
/// absent, not a checkpoint, or another build's or scene's. A truncated or damaged one throws.
bool loadCheckpoint(const std::string& file, const CheckpointOwner& owner,
                    const std::function<void(BinaryReader&)>& state);

}  // namespace crater
