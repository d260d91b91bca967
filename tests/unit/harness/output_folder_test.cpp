// Files inside their folder, through no symbolic link, complete or not at all, gzip-compressed on request and read
// back alike; an output folder holds only its command's files (common/file_output, harness/io/output_folder;
// docs/security.md).
#include "common/file_output.hpp"
#include "harness/io/output_folder.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using pta::common::Encoding;
using pta::common::FileInput;
using pta::common::FileOutput;
using pta::common::write_file;
using pta::harness::OutputFolder;

/// A new, empty folder for one test, with a victim file beside it that no write may reach.
struct Place {
  fs::path root, folder, victim;
  explicit Place(const std::string& name) {
    root = fs::path(::testing::TempDir()) / ("output_folder_" + name);
    fs::remove_all(root);
    folder = root / "out";
    victim = root / "victim";
    fs::create_directories(root);
    std::ofstream(victim) << "precious\n";
  }
  [[nodiscard]] std::string victim_text() const {
    std::ifstream in(victim);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }
};

std::string text_of(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(FileOutput, ALinkUnderTheFileNameIsReplacedNotFollowed) {
  const Place place("link_name");
  fs::create_directories(place.folder);
  fs::create_symlink(place.victim, place.folder / "summary.json");
  write_file((place.folder / "summary.json").string(), "{}\n");
  EXPECT_EQ(place.victim_text(), "precious\n");
  EXPECT_FALSE(fs::is_symlink(place.folder / "summary.json"));
  EXPECT_EQ(text_of(place.folder / "summary.json"), "{}\n");
}

TEST(FileOutput, ALinkUnderThePartialNameIsRemovedNotFollowed) {
  const Place place("link_partial");
  fs::create_directories(place.folder);
  fs::create_symlink(place.victim, place.folder / "frames.log.partial");
  FileOutput out((place.folder / "frames.log").string());
  out.write("line\n");
  out.commit();
  EXPECT_EQ(place.victim_text(), "precious\n");
  EXPECT_EQ(text_of(place.folder / "frames.log"), "line\n");
  EXPECT_FALSE(fs::exists(place.folder / "frames.log.partial"));
}

TEST(FileOutput, ALinkOnTheFolderPathIsRefusedNamingIt) {
  const Place place("link_folder");
  fs::create_directories(place.root / "elsewhere");
  fs::create_symlink(place.root / "elsewhere", place.folder);
  try {
    write_file((place.folder / "junit.xml").string(), "<x/>\n");
    FAIL() << "written through a link";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'out' is a symbolic link"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(place.root / "elsewhere"));
}

TEST(FileOutput, UntilCommittedOnlyThePartialFileExistsAndThePreviousOneStays) {
  const Place place("partial");
  fs::create_directories(place.folder);
  const fs::path file = place.folder / "diagnosis.json";
  write_file(file.string(), "old and complete\n");
  {
    FileOutput out(file.string());
    out.write("new and cut");
    EXPECT_EQ(text_of(file), "old and complete\n");
  } // destroyed uncommitted: a process that ends mid-file
  EXPECT_EQ(text_of(file), "old and complete\n");
  EXPECT_EQ(text_of(place.folder / "diagnosis.json.partial"), "new and cut");
}

TEST(FileOutput, AppendKeepsTheFirstFailureAndLeavesThePartialFile) {
  const Place place("append");
  fs::create_directories(place.folder);
  FileOutput out((place.folder / "signals.csv").string());
  out.append("a\n");
  out.finish();
  EXPECT_TRUE(out.error().empty()) << out.error();
  out.append("after the end\n");
  EXPECT_NE(out.error().find("signals.csv: writing failed"), std::string::npos) << out.error();
  EXPECT_EQ(text_of(place.folder / "signals.csv"), "a\n");
}

/// All of a file's text through FileInput (decompressed when it is gzip), or the first error's message after it.
std::string read_back(const fs::path& path, std::uintmax_t max_bytes = 1 << 30) {
  FileInput in(path.string(), max_bytes);
  std::string text;
  try {
    for (std::string line; std::getline(in, line);) text += line + "\n";
  } catch (const std::runtime_error& e) {
    text += std::string("ERROR ") + e.what();
  }
  return text;
}

/// Lines enough to fill several of the compressor's output chunks.
std::string many_lines() {
  std::string text;
  for (int k = 0; k < 40000; ++k) text += "(" + std::to_string(k * 977 % 100003) + ".000000) vcan0 100#0102\n";
  return text;
}

TEST(FileOutput, GzipIsWhatGzipReadsAndReadsBackAsWritten) {
  const Place place("gzip");
  fs::create_directories(place.folder);
  const fs::path file = place.folder / "frames.log.gz";
  const std::string text = many_lines();
  FileOutput out(file.string(), Encoding::gzip);
  out.write(text.substr(0, 1000));
  out.write(text.substr(1000));
  out.commit();
  const std::string bytes = text_of(file);
  ASSERT_GE(bytes.size(), 2U);
  EXPECT_EQ(bytes.substr(0, 2), "\x1f\x8b"); // gzip's magic
  EXPECT_LT(bytes.size(), text.size() / 3);
  EXPECT_EQ(read_back(file), text);
}

TEST(FileOutput, EachGzipWriteCanBeReadBackBeforeTheStreamEnds) {
  const Place place("gzip_partial");
  fs::create_directories(place.folder);
  const fs::path file = place.folder / "signals.csv.gz";
  {
    FileOutput out(file.string(), Encoding::gzip);
    out.write("t_s,z_m\n0,0.018\n");
  } // a writer killed before its end: the partial file holds the write, flushed through, without gzip's trailer
  EXPECT_EQ(read_back(place.folder / "signals.csv.gz.partial"),
            "t_s,z_m\n0,0.018\nERROR " + file.string() +
                ".partial: the compressed data ends early (a file cut off, or still being written); `zcat` "
                "recovers what it holds");
}

TEST(FileInput, APlainFileIsReadAsItIsAndRereadFromTheStart) {
  const Place place("plain");
  fs::create_directories(place.folder);
  for (const Encoding encoding : {Encoding::plain, Encoding::gzip}) {
    const fs::path file = place.folder / (encoding == Encoding::gzip ? "a.csv.gz" : "a.csv");
    FileOutput out(file.string(), encoding);
    out.write("first\nsecond\n");
    out.commit();
    FileInput in(file.string(), 1 << 20);
    std::string line;
    ASSERT_TRUE(std::getline(in, line));
    EXPECT_EQ(in.tellg(), 6);
    in.seekg(0);
    ASSERT_TRUE(std::getline(in, line));
    EXPECT_EQ(line, "first") << file;
  }
}

TEST(FileInput, DamagedOrOversizedCompressedDataIsRefusedNamingTheFile) {
  const Place place("damaged");
  fs::create_directories(place.folder);
  const fs::path file = place.folder / "frames.log.gz";
  FileOutput out(file.string(), Encoding::gzip);
  out.write(many_lines());
  out.commit();
  EXPECT_NE(read_back(file, 100000)
                .find(file.string() + ": decompresses to more than the 100000 bytes an input may "
                                      "have"),
            std::string::npos);
  std::string bytes = text_of(file);
  for (size_t k = bytes.size() / 2; k < bytes.size() / 2 + 16; ++k) bytes[k] = static_cast<char>(~bytes[k]);
  write_file(file.string(), bytes);
  const std::string damaged = read_back(file);
  EXPECT_NE(damaged.find(file.string() + ": the compressed data is damaged: "), std::string::npos) << damaged;
  EXPECT_EQ(damaged.find("<fd:"), std::string::npos) << damaged;
  EXPECT_THROW(FileInput((place.folder / "none").string(), 1), std::runtime_error);
}

TEST(OutputFolder, AnEarlierRunsFilesAreRemovedAndLinksNotFollowed) {
  const Place place("stale");
  { const OutputFolder first(place.folder.string()); }
  write_file((place.folder / "controller.log").string(), "an earlier run's\n");
  fs::create_directories(place.folder / "replay");
  write_file((place.folder / "replay" / "report.html").string(), "<p>\n");
  fs::create_symlink(place.victim, place.folder / "emulator.json");
  fs::create_symlink(place.root, place.folder / "up");
  { const OutputFolder second(place.folder.string()); }
  std::vector<std::string> left;
  for (const auto& entry : fs::directory_iterator(place.folder)) left.push_back(entry.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{pta::harness::output_folder_mark});
  EXPECT_EQ(place.victim_text(), "precious\n");
}

TEST(OutputFolder, AFolderWithFilesNoCommandWroteIsRefusedAndKept) {
  const Place place("foreign");
  fs::create_directories(place.folder);
  std::ofstream(place.folder / "notes.txt") << "mine\n";
  try {
    const OutputFolder folder(place.folder.string());
    FAIL() << "taken";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("holds notes.txt, which no pta-harness command wrote"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(text_of(place.folder / "notes.txt"), "mine\n");
  EXPECT_FALSE(fs::exists(place.folder / ".lock"));
}

TEST(OutputFolder, AFolderHoldingAnInputOfTheCommandIsRefused) {
  const Place place("input");
  { const OutputFolder first(place.folder.string()); }
  write_file((place.folder / "frames.log").string(), "(0.0) vcan0 100#00\n");
  EXPECT_THROW(OutputFolder(place.folder.string(), {(place.folder / "frames.log").string()}), std::runtime_error);
  EXPECT_TRUE(fs::exists(place.folder / "frames.log"));
  EXPECT_NO_THROW(OutputFolder((place.folder / "diagnosis").string(), {(place.folder / "frames.log").string()}));
}

TEST(OutputFolder, ALinkedLockFileIsRemovedNotFollowed) {
  const Place place("lock_link");
  { const OutputFolder first(place.folder.string()); }
  fs::create_symlink(place.victim, place.folder / ".lock");
  {
    const OutputFolder second(place.folder.string());
    EXPECT_FALSE(fs::is_symlink(place.folder / ".lock"));
  }
  EXPECT_EQ(place.victim_text(), "precious\n");
}

} // namespace
