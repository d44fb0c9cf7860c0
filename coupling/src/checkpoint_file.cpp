#include "sinter/coupling/checkpoint_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>
#include <zlib.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <sstream>

#include "sinter/coupling/atomic_file.hpp"

namespace sinter::coupling {
namespace fs = std::filesystem;

namespace {
constexpr std::size_t kUserBlock = 512;
constexpr const char* kMagic = "sinter checkpoint";
const unsigned char kHdf5Signature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};

// A file descriptor closed on every path.
struct Fd {
  int fd;
  explicit Fd(int f) : fd(f) {}
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
};

// Reads up to n bytes at `offset`; returns how many (fewer at the end of the file).
std::size_t read_at(int fd, void* buf, std::size_t n, off_t offset, const fs::path& path) {
  std::size_t got = 0;
  while (got < n) {
    const ssize_t r = ::pread(fd, static_cast<char*>(buf) + got, n - got, offset + static_cast<off_t>(got));
    if (r < 0) {
      if (errno == EINTR) continue;
      throw CheckpointRefused(fmt::format("{}: cannot be read: {}", path.string(), std::strerror(errno)));
    }
    if (r == 0) break;
    got += static_cast<std::size_t>(r);
  }
  return got;
}

// zlib's CRC-32 of the bytes from `from` to the end, and how many there were.
std::pair<std::uint64_t, std::uint64_t> checksum_after(int fd, std::size_t from, const fs::path& path) {
  std::array<char, 1 << 16> buf;
  uLong h = ::crc32(0L, Z_NULL, 0);
  std::uint64_t total = 0;
  for (off_t at = static_cast<off_t>(from);;) {
    const std::size_t n = read_at(fd, buf.data(), buf.size(), at, path);
    if (n == 0) break;
    h = ::crc32(h, reinterpret_cast<const Bytef*>(buf.data()), static_cast<uInt>(n));
    total += n;
    at += static_cast<off_t>(n);
  }
  return {h, total};
}

std::string header_text(const CheckpointSchema& schema, std::uint64_t bytes, std::uint64_t hash) {
  return fmt::format("{}\nformat {}\nschema {}\nbytes {}\ncrc32 {:08x}\n", kMagic, schema.format, schema.version,
                     bytes, hash);
}

// Writes the integrity header into the user block of the closed HDF5 file `tmp`.
void seal(const fs::path& tmp, const CheckpointSchema& schema) {
  Fd f(::open(tmp.c_str(), O_RDWR));
  if (f.fd < 0) throw std::runtime_error(tmp.string() + ": cannot reopen to seal it: " + std::strerror(errno));
  const auto [hash, after] = checksum_after(f.fd, kUserBlock, tmp);
  std::string h = header_text(schema, after + kUserBlock, hash);
  if (h.size() >= kUserBlock) throw std::logic_error("checkpoint header longer than its user block");
  h.resize(kUserBlock, '\0');
  if (::pwrite(f.fd, h.data(), h.size(), 0) != static_cast<ssize_t>(h.size()))
    throw std::runtime_error(tmp.string() + ": writing its checksum failed: " + std::strerror(errno));
}
}  // namespace


fs::path previous_checkpoint(const fs::path& path) {
  return path.parent_path() / (path.stem().string() + ".previous" + path.extension().string());
}

namespace {
fs::path damaged_checkpoint(const fs::path& path) {
  return path.parent_path() / (path.stem().string() + ".damaged" + path.extension().string());
}
}  // namespace

CheckpointCheck verify_checkpoint_file(const fs::path& path, const CheckpointSchema& expected) {
  const std::string name = path.string();
  Fd f(::open(path.c_str(), O_RDONLY));
  if (f.fd < 0) throw CheckpointRefused(fmt::format("{}: cannot be opened: {}", name, std::strerror(errno)));
  std::array<char, kUserBlock> block{};
  const std::size_t got = read_at(f.fd, block.data(), block.size(), 0, path);
  if (got >= sizeof kHdf5Signature && std::memcmp(block.data(), kHdf5Signature, sizeof kHdf5Signature) == 0)
    return {1, false};  // schema 1: written before checkpoints carried a checksum
  if (got < kUserBlock || std::strncmp(block.data(), kMagic, std::strlen(kMagic)) != 0)
    throw CheckpointRefused(fmt::format("{}: not a sinter checkpoint, or its first {} bytes are damaged (no integrity "
                                        "header, no HDF5 signature)",
                                        name, kUserBlock));
  std::istringstream in(std::string(block.data(), ::strnlen(block.data(), block.size())));
  std::string line, key, format, hash_hex;
  long long schema = -1;
  unsigned long long bytes = 0;
  std::getline(in, line);  // the magic line
  while (std::getline(in, line)) {
    std::istringstream kv(line);
    kv >> key;
    if (key == "format") kv >> format;
    else if (key == "schema") kv >> schema;
    else if (key == "bytes") kv >> bytes;
    else if (key == "crc32") kv >> hash_hex;
  }
  if (format.empty() || schema < 0 || bytes == 0 || hash_hex.size() != 8)
    throw CheckpointRefused(name + ": its integrity header is damaged (format, schema, bytes or checksum unreadable)");
  if (format != expected.format)
    throw CheckpointRefused(fmt::format("{}: is a {} file, not a {} (another kind of checkpoint)", name, format,
                                        expected.format));
  const int oldest = expected.oldest > 0 ? expected.oldest : expected.version;
  if (schema < oldest || schema > expected.version)
    throw CheckpointRefused(fmt::format("{}: has checkpoint schema {}; this sinter reads schemas 1{}: resume it with "
                                        "the sinter that wrote it",
                                        name, schema,
                                        oldest == expected.version ? fmt::format(" and {}", oldest)
                                                                   : fmt::format(" and {} to {}", oldest, expected.version)));
  const auto [hash, after] = checksum_after(f.fd, kUserBlock, path);
  const std::uint64_t size = after + kUserBlock;
  if (size < bytes)
    throw CheckpointRefused(fmt::format("{}: is truncated: {} of its {} bytes are there", name, size, bytes));
  if (size > bytes)
    throw CheckpointRefused(fmt::format("{}: has {} bytes, {} more than when it was written", name, size, size - bytes));
  if (fmt::format("{:08x}", hash) != hash_hex)
    throw CheckpointRefused(fmt::format("{}: its contents changed after it was written (CRC-32 {:08x}, recorded {})",
                                        name, hash, hash_hex));
  return {static_cast<int>(schema), true, static_cast<std::uint32_t>(hash)};
}

void write_checkpoint_file(const fs::path& path, const CheckpointSchema& schema,
                           const std::function<void(H5File&)>& fill,
                           const std::function<void(const fs::path&)>& read_back) {
  write_atomic(
      path,
      [&](const fs::path& tmp) {
        {
          auto f = H5File::create(tmp, kUserBlock);
          f.attribute("/", "schema_version", static_cast<std::int64_t>(schema.version));
          fill(f);
          f.close();
        }
        seal(tmp, schema);  // the checksum of the bytes on disk; the read-back below checks what they hold
        try {
          read_back(tmp);
        } catch (const std::exception& e) {
          throw std::runtime_error(fmt::format("the checkpoint just written does not read back: {}", e.what()));
        }
      },
      previous_checkpoint(path));
}

std::uint32_t write_sealed_file(const fs::path& path, const CheckpointSchema& schema,
                                const std::function<void(H5File&)>& fill) {
  std::uint32_t crc = 0;
  write_atomic(path, [&](const fs::path& tmp) {
    {
      auto f = H5File::create(tmp, kUserBlock);
      f.attribute("/", "schema_version", static_cast<std::int64_t>(schema.version));
      fill(f);
      f.close();
    }
    seal(tmp, schema);
    crc = verify_checkpoint_file(tmp, schema).crc;
  });
  return crc;
}

ResumeCheckpoint checkpoint_to_resume(const fs::path& path, const CheckpointSchema& schema, bool use_previous,
                                      const std::function<std::string(const fs::path&)>& describe) {
  const fs::path prev = previous_checkpoint(path);
  auto usable = [&](const fs::path& p, std::string* why) {
    try {
      verify_checkpoint_file(p, schema);
      return true;
    } catch (const CheckpointRefused& e) {
      if (why) *why = e.what();
      return false;
    }
  };
  if (use_previous) {
    if (!fs::exists(prev))
      throw CheckpointRefused(prev.string() + ": --previous-checkpoint: there is no previous checkpoint");
    std::string why;
    if (!usable(prev, &why)) throw CheckpointRefused(why + " (--previous-checkpoint)");
    return {prev, true, fmt::format("resuming from {} ({})", prev.string(), describe(prev))};
  }
  if (!fs::exists(path)) {
    if (fs::exists(prev) && usable(prev, nullptr))
      return {prev, true,
              fmt::format("{} is missing (the run stopped while replacing it); resuming from {} ({})", path.string(),
                          prev.string(), describe(prev))};
    return {};
  }
  std::string why;
  if (usable(path, &why)) return {path, false, ""};
  std::string earlier;
  if (fs::exists(prev) && usable(prev, nullptr))
    earlier = fmt::format("the previous checkpoint {} ({}) is intact: add --previous-checkpoint to resume from it",
                          prev.string(), describe(prev));
  else
    earlier = fs::exists(prev) ? prev.string() + " is damaged too: the run must start again"
                               : "there is no earlier checkpoint: the run must start again";
  throw CheckpointRefused(why + "; " + earlier);
}

void promote_previous_checkpoint(const fs::path& path) {
  const fs::path prev = previous_checkpoint(path);
  if (fs::exists(path)) fs::rename(path, damaged_checkpoint(path));
  fs::rename(prev, path);
}

}  // namespace sinter::coupling
