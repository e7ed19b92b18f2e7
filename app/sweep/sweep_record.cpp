#include "app/sweep/sweep_record.hpp"

#include <fcntl.h>
#include <fmt/core.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "engine/io/output_file.hpp"

namespace magchain {

namespace fs = std::filesystem;

namespace {
std::string errno_text() { return std::strerror(errno); }

void write_all(int fd, const std::string& text, const fs::path& path) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw SweepRecordError(fmt::format("{}: cannot write: {}", path.string(), errno_text()));
    }
    done += static_cast<std::size_t>(n);
  }
}

// Writes PATH.tmp, fsyncs it and renames it over PATH.
void write_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  int fd = -1;
  try {  // (a FIFO, socket, device or folder at either name is refused by name)
    require_regular_or_absent(path.string());
    fd = open_output_fd(tmp.string(), OutputMode::Truncate);
  } catch (const std::runtime_error& e) {
    throw SweepRecordError(e.what());
  }
  try {
    write_all(fd, text, tmp);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0)
    throw SweepRecordError(fmt::format("{}: cannot write: {}", tmp.string(), errno_text()));
  try {
    rename_output(tmp.string(), path.string());
  } catch (const std::runtime_error& e) {
    throw SweepRecordError(e.what());
  }
}

std::string shown(const nlohmann::json& v) {
  if (v.is_null()) return "(none)";
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}
}  // namespace

SweepRecord::SweepRecord(fs::path dir, nlohmann::json header)
    : dir_(std::move(dir)), header_(std::move(header)) {}

SweepRecord::SweepRecord(SweepRecord&& o) noexcept
    : dir_(std::move(o.dir_)),
      header_(std::move(o.header_)),
      trials_(std::move(o.trials_)),
      notes_(std::move(o.notes_)),
      fd_(o.fd_) {
  o.fd_ = -1;
}

SweepRecord::~SweepRecord() {
  if (fd_ >= 0) ::close(fd_);
}

SweepRecord SweepRecord::create(const fs::path& dir, const nlohmann::json& header) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw SweepRecordError(
        fmt::format("--out {}: cannot create the folder: {}", dir.string(), ec.message()));
  SweepRecord r(dir, header);
  if (fs::exists(r.header_path()))
    throw SweepRecordError(
        fmt::format("--out {}: {} exists: the folder holds a sweep already (continue it "
                    "with --resume {}, or choose another folder)",
                    dir.string(), r.header_path().string(), dir.string()));
  // The log first, then the header: a folder with a header always has a log.
  r.open_log(false, 0);
  write_atomically(r.header_path(), header.dump(2) + "\n");
  return r;
}

namespace {
// The bytes of one of the record's files; throws SweepRecordError naming it.
std::string read_record_file(const fs::path& dir, const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw SweepRecordError(
        fmt::format("--resume {}: cannot read {}: {}", dir.string(), file.string(), errno_text()));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

SweepRecord SweepRecord::open(const fs::path& dir) {
  if (!fs::is_directory(dir))
    throw SweepRecordError(fmt::format("--resume {}: not a folder", dir.string()));
  SweepRecord r(dir, {});
  const fs::path hp = r.header_path();
  try {
    r.header_ = nlohmann::json::parse(read_record_file(dir, hp));
  } catch (const nlohmann::json::parse_error& e) {
    throw SweepRecordError(
        fmt::format("{}: not a magchain sweep record (not JSON: byte {})", hp.string(), e.byte));
  }
  if (!r.header_.is_object() ||
      r.header_.value("format", nlohmann::json()).dump() != nlohmann::json(kSweepFormat).dump())
    throw SweepRecordError(fmt::format("{}: not a magchain sweep record (no \"format\": \"{}\")",
                                       hp.string(), kSweepFormat));
  if (r.header_.value("version", 0) != kSweepFormatVersion)
    throw SweepRecordError(
        fmt::format("{}: sweep record version {}; this program reads version {}", hp.string(),
                    shown(r.header_.value("version", nlohmann::json())), kSweepFormatVersion));
  for (const char* key : {"scenario", "sweep", "params"})
    if (!r.header_.contains(key))
      throw SweepRecordError(
          fmt::format("{}: not a magchain sweep record (no \"{}\")", hp.string(), key));

  const fs::path lp = dir / "trials.jsonl";
  const std::string text = read_record_file(dir, lp);
  std::size_t pos = 0, valid = 0;
  int line = 0;
  while (pos < text.size()) {
    ++line;
    const std::size_t end = text.find('\n', pos);
    const bool whole = end != std::string::npos;
    const std::string body = text.substr(pos, (whole ? end : text.size()) - pos);
    std::string problem;
    TrialOutcome t;
    try {
      t = trial_from_json(nlohmann::json::parse(body));
    } catch (const std::exception& e) {
      problem = e.what();
    }
    const bool last = !whole || end + 1 == text.size();
    if (!problem.empty() || !whole) {
      if (!last)
        throw SweepRecordError(fmt::format("{}: line {} (byte offset {}): not a trial record: {}",
                                           lp.string(), line, pos, problem));
      // A kill while the line was written: the trial is run again.
      r.notes_.push_back(
          fmt::format("{}: ignored the torn last line {} ({} bytes at byte offset {}): its trial "
                      "runs again",
                      lp.string(), line, text.size() - pos, pos));
      break;
    }
    r.trials_.push_back(std::move(t));
    pos = end + 1;
    valid = pos;
  }
  r.open_log(valid != text.size(), valid);
  return r;
}

void SweepRecord::open_log(bool truncate_to_valid, std::uintmax_t valid_bytes) {
  const fs::path lp = dir_ / "trials.jsonl";
  if (truncate_to_valid) {
    std::error_code ec;
    fs::resize_file(lp, valid_bytes, ec);
    if (ec)
      throw SweepRecordError(
          fmt::format("{}: cannot drop the torn last line: {}", lp.string(), ec.message()));
  }
  try {
    fd_ = open_output_fd(lp.string(), OutputMode::Append);
  } catch (const std::runtime_error& e) {
    throw SweepRecordError(e.what());
  }
}

void SweepRecord::append(const TrialOutcome& trial) {
  const fs::path lp = dir_ / "trials.jsonl";
  write_all(fd_, to_json(trial).dump() + "\n", lp);
  if (::fsync(fd_) != 0)
    throw SweepRecordError(fmt::format("{}: fsync: {}", lp.string(), errno_text()));
  trials_.push_back(trial);
}

void SweepRecord::write_table(const std::string& csv) const {
  write_atomically(dir_ / "table.csv", csv);
}

std::string header_difference(const nlohmann::json& here, const nlohmann::json& recorded,
                              const std::string& file) {
  auto compare = [&](const char* section, const std::string& prefix) -> std::string {
    const nlohmann::json& a = here.contains(section) ? here[section] : nlohmann::json::object();
    const nlohmann::json& b = recorded.contains(section) && recorded[section].is_object()
                                  ? recorded[section]
                                  : nlohmann::json::object();
    for (const auto& [key, value] : a.items()) {
      const nlohmann::json other = b.contains(key) ? b[key] : nlohmann::json();
      if (value != other)
        return fmt::format("{}{} is {} here, {} in {}", prefix, key, shown(value), shown(other),
                           file);
    }
    for (const auto& [key, value] : b.items())
      if (!a.contains(key))
        return fmt::format("{}{} is (none) here, {} in {}", prefix, key, shown(value), file);
    return "";
  };
  if (std::string d = compare("sweep", "--"); !d.empty()) return d;
  return compare("params", "");
}

}  // namespace magchain
