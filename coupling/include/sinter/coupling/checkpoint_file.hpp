#pragma once
// A checkpoint on disk (a build's and a DEM run's checkpoint.h5): an HDF5 file whose 512-byte user block
// (HDF5 skips it when reading) holds an integrity header over everything after it:
//
//   sinter checkpoint
//   format sinter-checkpoint-1        the kind of checkpoint (the HDF5 "format" attribute too)
//   schema 2                          the layout version of this file
//   bytes 123456                      the file's size
//   crc32 01234567                    zlib's CRC-32 of bytes 512 to the end
//
// A checkpoint is verified after it is written and before it replaces the previous one, which is kept as
// checkpoint.previous.h5; a resume verifies it again before trusting a byte of it. Files of schema 1 (before
// the header existed) start with HDF5's own signature and are read unverified.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>

#include "sinter/coupling/hdf5_file.hpp"

namespace sinter::coupling {

struct CheckpointSchema {
  std::string format;  // "sinter-checkpoint-1" (a build), "sinter-dem-checkpoint-1" (a DEM run)
  int version = 0;     // the layout this program writes
  int oldest = 0;      // the oldest sealed layout it still reads (0: version only); schema 1 is always read
};
inline constexpr int kCheckpointSchemaVersion = 2;  // 1: no integrity header (read unverified)

// A checkpoint that must not be used: damaged (truncated, changed bytes, unreadable, inconsistent contents) or
// of a schema this program does not read. what() says which and why.
class CheckpointRefused : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

struct CheckpointCheck {
  int schema = 0;         // the file's schema version
  bool verified = false;  // its checksum was checked (false for schema 1, which has none)
  std::uint32_t crc = 0;  // the CRC-32 it was verified against
};

// Checks the header, the size and the checksum of the checkpoint at `path` against `expected`.
// Throws CheckpointRefused naming the file and what is wrong.
CheckpointCheck verify_checkpoint_file(const std::filesystem::path& path, const CheckpointSchema& expected);

// Writes a checkpoint: fill(f) under a temporary name, a checked close, the integrity header, then
// `read_back(tmp)` (the reader a resume uses: it throws if the contents do not read back), then the previous
// checkpoint at `path` becomes previous_checkpoint(path) and the new one takes its place. On any failure the
// temporary is removed and both older checkpoints are left as they were.
void write_checkpoint_file(const std::filesystem::path& path, const CheckpointSchema& schema,
                           const std::function<void(H5File&)>& fill,
                           const std::function<void(const std::filesystem::path&)>& read_back);

// Writes a sealed file of a checkpoint's kind that is never replaced (a segment of a checkpoint's append-only
// record, which every later checkpoint references by its CRC-32): fill(f) under a temporary name, a checked
// close, the integrity header, then the rename. Returns the CRC-32 in its header.
std::uint32_t write_sealed_file(const std::filesystem::path& path, const CheckpointSchema& schema,
                                const std::function<void(H5File&)>& fill);

// DIR/checkpoint.h5 -> DIR/checkpoint.previous.h5: the checkpoint before the last one.
std::filesystem::path previous_checkpoint(const std::filesystem::path& path);

// The checkpoint a resume of `path` (DIR/checkpoint.h5) reads, verified. A missing one (a stop between the
// two renames of write_checkpoint_file) falls back to the previous one. A damaged one is refused: the
// CheckpointRefused message names what is wrong and, when the previous checkpoint verifies, describes it
// (describe(file), e.g. "layers 1 to 4") and says that `--previous-checkpoint` resumes from it.
// `use_previous`: the user asked for the previous checkpoint (it must verify). Returns an empty path when
// neither file exists. Reads only: promote_previous_checkpoint() makes the change once the run owns DIR.
struct ResumeCheckpoint {
  std::filesystem::path path;  // the file to read; empty: none (the run starts from its beginning)
  bool promote = false;        // it is the previous checkpoint: promote it before the run writes its next one
  std::string note;            // for the console: which file, and why; "" for checkpoint.h5 as usual
};
ResumeCheckpoint checkpoint_to_resume(const std::filesystem::path& path, const CheckpointSchema& schema,
                                      bool use_previous,
                                      const std::function<std::string(const std::filesystem::path&)>& describe);
// The previous checkpoint becomes `path` again; the damaged one there (if any) is kept as
// checkpoint.damaged.h5, so the next write does not rotate it over the good one.
void promote_previous_checkpoint(const std::filesystem::path& path);


}  // namespace sinter::coupling
