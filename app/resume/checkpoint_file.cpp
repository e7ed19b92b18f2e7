#include "app/resume/checkpoint_file.hpp"

#include <zlib.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "engine/io/output_file.hpp"

namespace magchain {

namespace {

constexpr char kMagic[8] = {'M', 'G', 'C', 'H', 'S', 'A', 'V', 'E'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kHeader = 32;

template <class T>
void put(std::vector<std::uint8_t>& out, T v) {
  const auto* b = reinterpret_cast<const std::uint8_t*>(&v);
  out.insert(out.end(), b, b + sizeof v);
}
template <class T>
T get(const std::vector<std::uint8_t>& in, std::size_t at) {
  T v;
  std::memcpy(&v, in.data() + at, sizeof v);
  return v;
}

std::uint32_t crc_of(const std::uint8_t* data, std::size_t n) {
  uLong crc = crc32(0L, Z_NULL, 0);
  while (n > 0) {  // zlib takes uInt lengths
    const uInt chunk = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    crc = crc32(crc, data, chunk);
    data += chunk;
    n -= chunk;
  }
  return static_cast<std::uint32_t>(crc);
}

[[noreturn]] void bad(const std::string& path, std::size_t at, const std::string& what) {
  throw std::runtime_error(path + ": byte " + std::to_string(at) + ": " + what);
}

}  // namespace

void write_checkpoint_file(const std::string& path, const CheckpointFile& f) {
  std::vector<std::uint8_t> out;
  out.reserve(kHeader + f.scenario.size() + f.blob.size() + 4);
  out.insert(out.end(), kMagic, kMagic + sizeof kMagic);
  put<std::uint32_t>(out, kVersion);
  put<std::uint32_t>(out, 0);
  put<std::uint64_t>(out, f.scenario.size());
  put<std::uint64_t>(out, f.blob.size());
  out.insert(out.end(), f.scenario.begin(), f.scenario.end());
  out.insert(out.end(), f.blob.begin(), f.blob.end());
  put<std::uint32_t>(out, crc_of(out.data(), out.size()));

  // Refused before anything is written: a FIFO, socket, device or folder at PATH (or at
  // PATH.tmp) is named, never opened, written into or renamed over.
  require_regular_or_absent(path);
  const std::string tmp = path + ".tmp";
  std::FILE* o = open_output_file(tmp, OutputMode::Truncate);
  const bool written = std::fwrite(out.data(), 1, out.size(), o) == out.size();
  if (std::fclose(o) != 0 || !written) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": writing the checkpoint file failed (disk full?)");
  }
  rename_output(tmp, path);
}

bool is_checkpoint_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[sizeof kMagic] = {};
  in.read(head, sizeof head);
  return in.gcount() == sizeof head && std::memcmp(head, kMagic, sizeof kMagic) == 0;
}

CheckpointFile read_checkpoint_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the checkpoint file");
  const std::vector<std::uint8_t> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (data.size() < sizeof kMagic || std::memcmp(data.data(), kMagic, sizeof kMagic) != 0)
    bad(path, 0, "not a magchain checkpoint file (bad magic number)");
  if (data.size() < kHeader)
    bad(path, data.size(), "truncated: " + std::to_string(data.size()) + " bytes, the header needs " +
                               std::to_string(kHeader));
  const auto version = get<std::uint32_t>(data, 8);
  if (version != kVersion)
    bad(path, 8, "unsupported checkpoint file version " + std::to_string(version) + " (this build reads " +
                     std::to_string(kVersion) + ")");
  const auto S = get<std::uint64_t>(data, 16);
  const auto B = get<std::uint64_t>(data, 24);
  const std::size_t body = data.size() - kHeader;
  if (S > body || B > body - S || body - S - B < 4)
    bad(path, data.size(), "truncated: the header announces " + std::to_string(S) + " bytes of scenario and " +
                               std::to_string(B) + " of state (+ 4 of checksum), the file holds " +
                               std::to_string(body) + " after the header");
  const std::size_t end = kHeader + S + B;
  if (data.size() != end + 4)
    bad(path, end + 4, std::to_string(data.size() - end - 4) + " bytes after the checksum");
  const auto stored = get<std::uint32_t>(data, end);
  const auto actual = crc_of(data.data(), end);
  if (stored != actual)
    bad(path, end, "checksum mismatch (CRC-32 stored " + std::to_string(stored) + ", computed " +
                       std::to_string(actual) + "): the file is damaged");
  CheckpointFile f;
  f.scenario.assign(reinterpret_cast<const char*>(data.data() + kHeader), S);
  f.blob.assign(data.begin() + static_cast<std::ptrdiff_t>(kHeader + S),
                data.begin() + static_cast<std::ptrdiff_t>(end));
  return f;
}

}  // namespace magchain
