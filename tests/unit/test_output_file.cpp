// engine/io/output_file: what stands at an output path is named when it is not a regular
// file, and opening or renaming onto it is refused without blocking. /dev/null is only
// stat-ed here (never opened for writing nor renamed over); the FIFO and the socket live
// in a temporary folder.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <iterator>
#include <string>
#include <vector>

#include "engine/io/output_file.hpp"
#include "tests/support/files.hpp"

namespace fs = std::filesystem;
using namespace magchain;

namespace {

class OutputFile : public testing::Test {
 protected:
  void SetUp() override { dir_ = magchain::test::make_temp_dir("magchain_outfile_"); }
  void TearDown() override {
    if (sock_ >= 0) ::close(sock_);
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
  int sock_ = -1;
};

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no exception)";
}

}  // namespace

TEST_F(OutputFile, NamesWhatIsNotARegularFile) {
  EXPECT_EQ(non_regular_kind(path("absent")), "");
  std::ofstream(path("plain")) << "x";
  EXPECT_EQ(non_regular_kind(path("plain")), "");
  fs::create_symlink(path("plain"), path("link_to_plain"));
  EXPECT_EQ(non_regular_kind(path("link_to_plain")), "");
  ASSERT_EQ(::mkfifo(path("fifo").c_str(), 0644), 0);
  EXPECT_EQ(non_regular_kind(path("fifo")), "a FIFO (named pipe)");
  fs::create_directories(path("folder"));
  EXPECT_EQ(non_regular_kind(path("folder")), "a folder");
  sock_ = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(sock_, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  ASSERT_LT(path("sock").size(), sizeof a.sun_path);
  std::strcpy(a.sun_path, path("sock").c_str());
  ASSERT_EQ(::bind(sock_, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  EXPECT_EQ(non_regular_kind(path("sock")), "a socket");
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  ASSERT_TRUE(S_ISCHR(st.st_mode));
  EXPECT_EQ(non_regular_kind("/dev/null"), "a character device");
  fs::create_symlink("/dev/null", path("dev"));
  EXPECT_EQ(non_regular_kind(path("dev")), "a character device");
  EXPECT_EQ(message_of([] { require_regular_or_absent("/dev/null"); }),
            "/dev/null: is a character device, not a regular file: refusing to write there");
}

// Opening a FIFO for writing would block until a reader comes; it is refused at once (the
// call runs on another thread, waited for at most 10 s, so a block fails the test).
TEST_F(OutputFile, OpeningAFifoIsRefusedWithoutBlocking) {
  ASSERT_EQ(::mkfifo(path("fifo").c_str(), 0644), 0);
  for (const OutputMode mode : {OutputMode::Truncate, OutputMode::Append}) {
    auto done = std::async(std::launch::async, [&] {
      return message_of([&] { ::close(open_output_fd(path("fifo"), mode)); });
    });
    ASSERT_EQ(done.wait_for(std::chrono::seconds(10)), std::future_status::ready)
        << "blocked on the FIFO";
    EXPECT_EQ(
        done.get(),
        path("fifo") + ": is a FIFO (named pipe), not a regular file: refusing to write there");
  }
  EXPECT_TRUE(fs::is_fifo(path("fifo")));
}

// A regular file is created, truncated or appended to, and the descriptor blocks again.
TEST_F(OutputFile, ARegularFileIsWrittenAsAsked) {
  std::FILE* f = open_output_file(path("a.txt"), OutputMode::Truncate);
  std::fputs("first\n", f);
  std::fclose(f);
  f = open_output_file(path("a.txt"), OutputMode::Append);
  std::fputs("second\n", f);
  EXPECT_EQ(::fcntl(::fileno(f), F_GETFL) & O_NONBLOCK, 0);
  std::fclose(f);
  std::ifstream in(path("a.txt"));
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(all, "first\nsecond\n");
  prepare_output_file(path("a.txt"), OutputMode::Truncate);
  EXPECT_EQ(fs::file_size(path("a.txt")), 0u);
}

// A temporary is never renamed over a FIFO or a folder: refused, the temporary removed,
// the FIFO left as it was; over a regular file the rename happens.
TEST_F(OutputFile, RenameOverANonRegularFileIsRefused) {
  ASSERT_EQ(::mkfifo(path("fifo").c_str(), 0644), 0);
  std::ofstream(path("t1")) << "x";
  EXPECT_EQ(message_of([&] { rename_output(path("t1"), path("fifo")); }),
            path("fifo") + ": is a FIFO (named pipe), not a regular file: refusing to write there");
  EXPECT_TRUE(fs::is_fifo(path("fifo")));
  EXPECT_FALSE(fs::exists(path("t1")));
  fs::create_directories(path("folder"));
  std::ofstream(path("t2")) << "x";
  EXPECT_NE(message_of([&] { rename_output(path("t2"), path("folder")); }).find("is a folder"),
            std::string::npos);
  std::ofstream(path("t3")) << "new";
  std::ofstream(path("plain")) << "old";
  rename_output(path("t3"), path("plain"));
  EXPECT_EQ(fs::file_size(path("plain")), 3u);
  EXPECT_FALSE(fs::exists(path("t3")));
}
