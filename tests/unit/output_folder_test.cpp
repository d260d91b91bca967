// Files inside their folder, through no symbolic link, complete or not at all; an output folder holds only its
// command's files (common/file_output, harness/output_folder; docs/security.md).
#include "common/file_output.hpp"
#include "harness/output_folder.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;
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
