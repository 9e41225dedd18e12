// What the readers and writers of core/ do with files that are not plain
// files: devices, symlinks, FIFOs, hard links, names at NAME_MAX, a UTF-8
// byte-order mark, a PGM whose header ends in CRLF, a path with a newline.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/internal/file_io.h"
#include "core/map.h"
#include "core/scan.h"
#include "core/sensor_model.h"

namespace lrfcal {
namespace {

namespace fs = std::filesystem;

// A fresh folder per test: ctest runs each test in its own process, at
// the same time as the others.
std::string FreshDir() {
  char pattern[] = "/tmp/lrfcal_file_io_XXXXXX";
  const char* dir = mkdtemp(pattern);
  EXPECT_NE(dir, nullptr);
  return dir == nullptr ? std::string("/tmp") : std::string(dir);
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void Write(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(WriteFileAtomically, WritesASymlinksTargetAndKeepsTheLink) {
  const std::string dir = FreshDir();
  Write(dir + "/target.json", "old\n");
  ASSERT_EQ(symlink("target.json", (dir + "/link.json").c_str()), 0);
  WriteFileAtomically(dir + "/link.json", "new\n");
  EXPECT_TRUE(fs::is_symlink(dir + "/link.json"));
  EXPECT_EQ(ReadAll(dir + "/target.json"), "new\n");
  // A dangling link: its target is made, the link stays.
  ASSERT_EQ(symlink("sub/made.json", (dir + "/dangling.json").c_str()), 0);
  fs::create_directory(dir + "/sub");
  WriteFileAtomically(dir + "/dangling.json", "made\n");
  EXPECT_TRUE(fs::is_symlink(dir + "/dangling.json"));
  EXPECT_EQ(ReadAll(dir + "/sub/made.json"), "made\n");
  fs::remove_all(dir);
}

TEST(WriteFileAtomically, KeepsTheTargetsMode) {
  const std::string dir = FreshDir();
  const std::string path = dir + "/secret.json";
  Write(path, "old\n");
  for (const fs::perms mode : {fs::perms::owner_read | fs::perms::owner_write,
                               fs::perms::owner_read | fs::perms::owner_write |
                                   fs::perms::group_read}) {
    fs::permissions(path, mode);
    WriteFileAtomically(path, "new\n");
    EXPECT_EQ(fs::status(path).permissions(), mode);
    EXPECT_EQ(ReadAll(path), "new\n");
  }
  fs::remove_all(dir);
}

TEST(WriteFileAtomically, WritesIntoADeviceAndLeavesItADevice) {
  const std::string dir = FreshDir();
  // Our own /dev/null (1, 3), in a scratch folder: the real one is never
  // at risk. Making a device needs root (CAP_MKNOD).
  const std::string null = dir + "/null";
  if (mknod(null.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0) {
    fs::remove_all(dir);
    GTEST_SKIP() << "cannot mknod here (not root?)";
  }
  WriteFileAtomically(null, "discarded\n");
  EXPECT_TRUE(fs::is_character_file(null));
  // A FIFO with a reader gets the bytes, and stays a FIFO.
  const std::string fifo = dir + "/fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  auto reader = std::async(std::launch::async, [&] { return ReadAll(fifo); });
  WriteFileAtomically(fifo, "through\n");
  EXPECT_EQ(reader.get(), "through\n");
  EXPECT_TRUE(fs::is_fifo(fifo));
  fs::remove_all(dir);
}

TEST(WriteFileAtomically, ADiskFullIsAnErrorNamingThePath) {
  if (!fs::is_character_file("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const std::string dir = FreshDir();
  // Through a link of ours: /dev/full itself is never renamed over, even
  // by the code before this fix.
  const std::string link = dir + "/full.json";
  ASSERT_EQ(symlink("/dev/full", link.c_str()), 0);
  const std::string error = ErrorOf([&] { WriteFileAtomically(link, "{}\n"); });
  EXPECT_TRUE(Contains(error, link + ": ")) << error;
  EXPECT_TRUE(Contains(error, "No space left on device")) << error;
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_TRUE(fs::is_character_file("/dev/full"));
  fs::remove_all(dir);
}

TEST(WriteFileAtomically, AFullLengthNameIsWritten) {
  const std::string dir = FreshDir();
  // NAME_MAX (255 bytes): the longest name a Linux file system takes.
  const std::string path = dir + "/" + std::string(250, 'r') + ".json";
  ASSERT_EQ(fs::path(path).filename().string().size(), 255u);
  WriteFileAtomically(path, "first\n");
  WriteFileAtomically(path, "second\n");
  EXPECT_EQ(ReadAll(path), "second\n");
  // Nothing else left in the folder: no temporary file.
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1);
  // UTF-8 names too: a cut temporary name must not split a character.
  std::string utf8;
  while (utf8.size() + 2 <= 250) utf8 += "\xC3\xA9";  // e acute
  const std::string wide = dir + "/" + utf8 + ".csv";
  WriteFileAtomically(wide, "x\n");
  EXPECT_EQ(ReadAll(wide), "x\n");
  fs::remove_all(dir);
}

TEST(WriteFileAtomically, AFolderIsRefusedAsAFolder) {
  const std::string dir = FreshDir();
  const std::string error = ErrorOf([&] { WriteFileAtomically(dir, "x"); });
  EXPECT_TRUE(Contains(error, dir + ": ")) << error;
  EXPECT_TRUE(Contains(error, "is a folder")) << error;
  fs::remove_all(dir);
}

TEST(SameFile, ComparesByIdentityNotByName) {
  const std::string dir = FreshDir();
  const std::string a = dir + "/a.csv", b = dir + "/b.csv";
  Write(a, "0,0,1,0\n");
  Write(b, "0,0,1,0\n");
  ASSERT_EQ(link(a.c_str(), (dir + "/hard.csv").c_str()), 0);
  ASSERT_EQ(symlink("a.csv", (dir + "/soft.csv").c_str()), 0);
  EXPECT_TRUE(SameFile(a, a));
  EXPECT_TRUE(SameFile(a, dir + "/./a.csv"));
  EXPECT_TRUE(SameFile(a, dir + "/hard.csv"));
  EXPECT_TRUE(SameFile(dir + "/soft.csv", a));
  EXPECT_FALSE(SameFile(a, b));  // equal bytes, two files
  // Files yet to be written: the same by their paths.
  EXPECT_TRUE(SameFile(dir + "/new.json", dir + "/sub/../new.json"));
  EXPECT_FALSE(SameFile(dir + "/new.json", dir + "/other.json"));
  EXPECT_FALSE(SameFile(dir + "/new.json", a));
  fs::remove_all(dir);
}

TEST(OpenForReading, AFifoWithNoWriterIsRefusedAtOnce) {
  const std::string dir = FreshDir();
  const std::string fifo = dir + "/scans.csv";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  auto opened = std::async(std::launch::async, [&] {
    std::ifstream in;
    return ErrorOf([&] { OpenForReading(fifo, "scans file", &in); });
  });
  if (opened.wait_for(std::chrono::seconds(10)) != std::future_status::ready) {
    // Blocked in open(): a writer that opens and closes frees it.
    close(open(fifo.c_str(), O_RDWR));
    ADD_FAILURE() << "OpenForReading blocked on a FIFO";
  }
  const std::string error = opened.get();
  EXPECT_TRUE(Contains(error, fifo + ": scans file is a pipe")) << error;
  fs::remove_all(dir);
}

TEST(ReadTextLine, AUtf8ByteOrderMarkIsSkipped) {
  const std::string bom = "\xEF\xBB\xBF";
  std::istringstream map_csv(bom + "x1,y1,x2,y2\n0,0,1,0\n1,0,1,1\n");
  EXPECT_EQ(ParseMap(map_csv, "m.csv").segments().size(), 2u);
  std::istringstream map_no_header(bom + "0,0,1,0\n");
  EXPECT_EQ(ParseMap(map_no_header, "m.csv").segments().size(), 1u);
  std::istringstream scans(bom + "scan,angle_deg,range_m\n0,0,1\n0,1,1\n");
  EXPECT_EQ(ParseScans(scans, "s.csv").at(0).size(), 2u);
  std::istringstream model(bom +
                           "name: bom\nfov_deg: 180\nstd_m: 0.01\n"
                           "max_range_m: 8\nmin_range_m: 0.1\n"
                           "linear_resolution_m: 0.001\n"
                           "angular_resolution_deg: 1\n");
  EXPECT_EQ(ParseSensorModel(model, "m.yaml").name, "bom");
  // Only at the start: inside a file it is no text of ours.
  std::istringstream late("0,0,1,0\n" + bom + "1,0,1,1\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ParseMap(late, "m.csv"); }), "m.csv:2:"));
}

class PgmFiles : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = FreshDir(); }
  void TearDown() override { fs::remove_all(dir_); }

  std::string LoadError(const std::string& pgm) {
    Write(dir_ + "/map.pgm", pgm);
    Write(dir_ + "/map.yaml",
          "image: map.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 0\n"
          "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
    return ErrorOf([&] { LoadMap(dir_ + "/map.yaml"); });
  }

  std::string dir_;
};

// Four black pixels in a row of 4 x 2: one wall.
const std::string kPixels("\0\0\0\0\xff\xff\xff\xff", 8);

TEST_F(PgmFiles, AHeaderEndingInCrlfIsRefusedAndNamed) {
  EXPECT_EQ(LoadError("P5 4 2 255\n" + kPixels), "(no error)");
  const std::string error = LoadError("P5\r\n4 2\r\n255\r\n" + kPixels);
  EXPECT_TRUE(Contains(error, dir_ + "/map.pgm: ")) << error;
  EXPECT_TRUE(Contains(error, "1 byte after the 4 x 2 pixels")) << error;
  EXPECT_TRUE(Contains(error, "CRLF")) << error;
}

TEST_F(PgmFiles, BytesAfterThePixelsAreRefused) {
  const std::string error = LoadError("P5 4 2 255\n" + kPixels + "junk");
  EXPECT_TRUE(Contains(error, dir_ + "/map.pgm: ")) << error;
  EXPECT_TRUE(Contains(error, "4 bytes after the 4 x 2 pixels")) << error;
  EXPECT_FALSE(Contains(error, "CRLF")) << error;
}

TEST_F(PgmFiles, TheByteAfterTheMaximumMustBeWhitespace) {
  const std::string error = LoadError("P5 4 2 255#\n" + kPixels);
  EXPECT_TRUE(Contains(error, "whitespace")) << error;
}

TEST(InputError, APathWithANewlineStaysOnOneLine) {
  const std::string what =
      InputError("maps/a\nb.csv", 3, "bad '\n' here").what();
  EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  EXPECT_EQ(what, "\"maps/a\\nb.csv\":3: bad '\\n' here");
  // A plain path as it always was.
  EXPECT_EQ(std::string(InputError("maps/ab.csv", 0, "bad").what()),
            "maps/ab.csv: bad");
}

}  // namespace
}  // namespace lrfcal
