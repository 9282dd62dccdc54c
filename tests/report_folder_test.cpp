// A report folder is written as one step (StagedFolder): a failure while writing leaves no
// half-written report and an older report untouched. The CLI tests make real writes fail,
// as a full disk does, with a file size limit (ulimit -f), which binds root too.

#include <adaptrace/report/staged_folder.h>
#include <adaptrace/util/errors.h>
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <stdexcept>

#include "test_support.h"

namespace adaptrace {
namespace {

namespace fs = std::filesystem;
using testing::FreshFolder;
using testing::ReadText;

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// Every file under `folder` (relative name -> bytes), hidden ones included.
std::map<std::string, std::string> Contents(const fs::path& folder) {
  std::map<std::string, std::string> files;
  if (!fs::exists(folder)) return files;
  for (const auto& entry : fs::recursive_directory_iterator(folder))
    if (entry.is_regular_file())
      files[fs::relative(entry.path(), folder).string()] = ReadText(entry.path());
  return files;
}

// Names in `folder` starting with a dot: staging folders and temporary files.
std::vector<std::string> Hidden(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(folder))
    if (entry.path().filename().string().front() == '.') names.push_back(entry.path().string());
  return names;
}

TEST(StagedFolder, NothingAppearsBeforeCommitThenTheWholeFolderAtOnce) {
  const auto folder = FreshFolder("staged_new");
  const auto target = folder / "deeper" / "report";
  StagedFolder staged(target);
  EXPECT_EQ(staged.path().parent_path(), fs::absolute(target).parent_path());
  WriteText(staged.path() / "index.html", "new page");
  WriteText(staged.path() / "a.png", "png");
  EXPECT_FALSE(fs::exists(target));
  staged.Commit();
  EXPECT_EQ(Contents(target),
            (std::map<std::string, std::string>{{"a.png", "png"}, {"index.html", "new page"}}));
  EXPECT_TRUE(Hidden(folder).empty());

  // An empty folder is replaced the same way.
  fs::create_directories(folder / "empty");
  StagedFolder again(folder / "empty");
  WriteText(again.path() / "index.html", "page");
  again.Commit();
  EXPECT_EQ(Contents(folder / "empty"),
            (std::map<std::string, std::string>{{"index.html", "page"}}));
  EXPECT_TRUE(Hidden(folder).empty());
}

TEST(StagedFolder, AnOlderReportsFilesAreReplacedAndOtherFilesKept) {
  const auto folder = FreshFolder("staged_over_old");
  const auto target = folder / "report";
  fs::create_directories(target);
  WriteText(target / "index.html", "old page");
  WriteText(target / "notes.txt", "the user's");
  {
    StagedFolder staged(target / "");  // a trailing separator names the same folder
    WriteText(staged.path() / "index.html", "new page");
    WriteText(staged.path() / "a.png", "png");
    EXPECT_EQ(ReadText(target / "index.html"), "old page");
    staged.Commit();
  }
  EXPECT_EQ(Contents(target),
            (std::map<std::string, std::string>{
                {"a.png", "png"}, {"index.html", "new page"}, {"notes.txt", "the user's"}}));
  EXPECT_TRUE(Hidden(folder).empty());
}

TEST(StagedFolder, AFailureBeforeCommitRemovesTheStagingFolderAndLeavesTheOlderReport) {
  const auto folder = FreshFolder("staged_failure");
  const auto target = folder / "report";
  fs::create_directories(target);
  WriteText(target / "index.html", "old page");
  EXPECT_THROW(
      {
        StagedFolder staged(target);
        WriteText(staged.path() / "index.html", "half a pa");
        throw std::runtime_error("the disk is full");
      },
      std::runtime_error);
  EXPECT_EQ(Contents(target), (std::map<std::string, std::string>{{"index.html", "old page"}}));
  EXPECT_TRUE(Hidden(folder).empty());
  // And with no older report: no folder at all.
  EXPECT_THROW(
      {
        StagedFolder staged(folder / "fresh");
        WriteText(staged.path() / "a.png", "png");
        throw std::runtime_error("the disk is full");
      },
      std::runtime_error);
  EXPECT_FALSE(fs::exists(folder / "fresh"));
  EXPECT_TRUE(Hidden(folder).empty());
}

TEST(StagedFolder, SomethingNotARegularFileInTheWayMovesNothing) {
  const auto folder = FreshFolder("staged_in_the_way");
  const auto target = folder / "report";
  fs::create_directories(target / "index.html");  // a folder where the page goes
  WriteText(target / "notes.txt", "the user's");
  {
    StagedFolder staged(target);
    WriteText(staged.path() / "a.png", "png");
    WriteText(staged.path() / "index.html", "new page");
    try {
      staged.Commit();
      ADD_FAILURE() << "Commit replaced a folder";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("index.html exists and is not a regular file"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_FALSE(fs::exists(target / "a.png")) << "checked before anything moved";
  EXPECT_TRUE(fs::is_directory(target / "index.html"));
  EXPECT_TRUE(Hidden(folder).empty());
}

TEST(StagedFolder, ATargetThatIsAFileOrBelowAFileIsRefused) {
  const auto folder = FreshFolder("staged_file");
  WriteText(folder / "report", "a file");
  EXPECT_THROW(StagedFolder{folder / "report"}, InputError);
  EXPECT_THROW(StagedFolder{folder / "report" / "inside"}, InputError);
  EXPECT_EQ(ReadText(folder / "report"), "a file");
  EXPECT_TRUE(Hidden(folder).empty());
}

TEST(StagedFolder, ALinkToAFolderIsWrittenThroughAndStaysALink) {
  const auto folder = FreshFolder("staged_link");
  fs::create_directories(folder / "real");
  fs::create_directory_symlink("real", folder / "link");
  {
    StagedFolder staged(folder / "link");
    WriteText(staged.path() / "index.html", "new page");
    staged.Commit();
  }
  EXPECT_TRUE(fs::is_symlink(folder / "link"));
  EXPECT_EQ(ReadText(folder / "real" / "index.html"), "new page");
  EXPECT_TRUE(Hidden(folder).empty());
}

// `adaptrace ARGUMENTS` with files limited to `blocks` blocks (512 bytes in dash, 1024 in
// bash): a longer write fails with EFBIG as on a full disk (SIGXFSZ ignored).
testing::CliRun RunCliWithFileSizeLimit(const std::string& arguments, const fs::path& folder,
                                        int blocks) {
  const fs::path out = folder / "cli.stdout", err = folder / "cli.stderr";
  const std::string command =
      fmt::format("ulimit -f {}; trap '' XFSZ; exec '{}' {} >'{}' 2>'{}' </dev/null", blocks,
                  ADAPTRACE_CLI, arguments, out.string(), err.string());
  const int status = std::system(command.c_str());
  testing::CliRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = ReadText(out);
  run.err = ReadText(err);
  return run;
}

// The reports are small: PNGs of about 1.3 kB fit under the limit, the 10 kB reference.exr
// does not, so the failure comes after some files were written.
std::string TinyCompare(const fs::path& out, int seed) {
  return fmt::format(
      "compare builtin:fig5 --effect shadows --width 32 --height 24 --methods hard,uniform "
      "--max 4 --reference-rays 8 --no-cache --threads 2 -q --seed {} --out '{}'",
      seed, out.string());
}

TEST(ReportOnAFullDisk, CompareLeavesTheOlderReportAsItWasAndNoHalfFolder) {
  const auto folder = FreshFolder("compare_full_disk");
  const auto out = folder / "report";
  const auto first = testing::RunCli(TinyCompare(out, 1), folder);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const auto before = Contents(out);
  ASSERT_GT(before.size(), 5u);

  const auto run = RunCliWithFileSizeLimit(TinyCompare(out, 2), folder, 8);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_EQ(run.err.rfind("adaptrace: error: cannot write " + (out / "").string(), 0), 0u)
      << run.err;
  EXPECT_NE(run.err.find("File too large"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("no report was written to " + out.string()), std::string::npos) << run.err;
  EXPECT_EQ(Contents(out), before) << "the older report is untouched";
  EXPECT_TRUE(Hidden(folder).empty());

  // Without an older report: no folder at all.
  const auto fresh = folder / "fresh";
  const auto second = RunCliWithFileSizeLimit(TinyCompare(fresh, 2), folder, 8);
  EXPECT_EQ(second.exit_code, 1) << second.err;
  EXPECT_FALSE(fs::exists(fresh));
  EXPECT_TRUE(Hidden(folder).empty());
}

TEST(ReportOnAFullDisk, FiguresLeavesNoHalfFigureAndNoGallery) {
  const auto folder = FreshFolder("figures_full_disk");
  const auto out = folder / "figures";
  const auto run = RunCliWithFileSizeLimit(
      "figures --only fig3 --width 16 --height 12 --reference-rays 8 --no-cache --threads 2 -q "
      "--out '" +
          out.string() + "'",
      folder, 2);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("no report was written to " + (out / "fig3").string()), std::string::npos)
      << run.err;
  EXPECT_FALSE(fs::exists(out / "fig3"));
  EXPECT_FALSE(fs::exists(out / "index.html"));
  EXPECT_TRUE(Hidden(folder).empty());
}

TEST(ReportFolder, AnOutPathBelowAFileFailsBeforeRendering) {
  const auto folder = FreshFolder("compare_out_below_file");
  WriteText(folder / "file", "x");
  const auto run = testing::RunCli(TinyCompare(folder / "file" / "report", 1), folder);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_EQ(run.err.rfind("adaptrace: error: --out: cannot write the report folder ", 0), 0u)
      << run.err;
  EXPECT_EQ(ReadText(folder / "file"), "x");
  EXPECT_TRUE(Hidden(folder).empty());
}

}  // namespace
}  // namespace adaptrace
