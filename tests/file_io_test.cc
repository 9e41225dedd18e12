#include "core/internal/file_io.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.h"

namespace lrfcal {
namespace {

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(WriteFileAtomically, ReplacesTheFileWholeAndLeavesNoTemporary) {
  const std::string path = ::testing::TempDir() + "/file_io_test.txt";
  WriteFileAtomically(path, "first\n");
  WriteFileAtomically(path, std::string("second\0binary\n", 14));
  EXPECT_EQ(ReadAll(path), std::string("second\0binary\n", 14));
  EXPECT_FALSE(std::ifstream(path + ".tmp").good());
  std::remove(path.c_str());
}

TEST(WriteFileAtomically, AMissingFolderIsAnInputErrorNamingThePath) {
  const std::string path = ::testing::TempDir() + "/no/such/folder/r.json";
  try {
    WriteFileAtomically(path, "x");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(OpenForReading, OpensAFileAndRefusesAFolderOrNothing) {
  const std::string path = ::testing::TempDir() + "lrfcal_open_me.txt";
  std::ofstream(path) << "text";
  std::ifstream in;
  OpenForReading(path, "text file", &in);
  std::string word;
  in >> word;
  EXPECT_EQ(word, "text");
  std::remove(path.c_str());
  std::ifstream folder;
  try {
    OpenForReading(::testing::TempDir(), "map file", &folder);
    ADD_FAILURE() << "a folder was opened";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("map file is a folder, not a file"),
              std::string::npos)
        << e.what();
  }
  std::ifstream missing;
  try {
    OpenForReading(path, "map file", &missing);
    ADD_FAILURE() << "a missing file was opened";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot open map file");
  }
}

}  // namespace
}  // namespace lrfcal
