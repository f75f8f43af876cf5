// read_tar / extract_tar on archives GNU tar writes in its three formats
// (ustar, pax, gnu) from a real folder, and on hand-made headers for what
// each hostile or broken archive gets.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "common/error.h"
#include "scene/tar_archive.h"
#include "temp_dir.h"

namespace {

namespace fs = std::filesystem;
using graft::scene::read_tar;
using graft::scene::TarLimits;

std::string file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
}

// The folder every format must round-trip: a JSON file, binary images, an
// empty file, and a path longer than the 100 bytes of the old name field.
std::map<std::string, std::string> sample_tree(const fs::path& root) {
  std::mt19937 rng(3);
  std::string image(70000, '\0');
  for (char& c : image) c = static_cast<char>(rng());
  const std::string deep = "frames/" + std::string(60, 'd') + "/" + std::string(60, 'e') + "/000042.png";
  const std::map<std::string, std::string> files = {
      {"scene.json", R"({"format": "graft.scene/1"})"},
      {"frames/000000.png", image},
      {"frames/empty.txt", ""},
      {deep, image.substr(0, 1234)},
  };
  for (const auto& [path, bytes] : files) write(root / path, bytes);
  return files;
}

class TarFormats : public ::testing::TestWithParam<std::string> {};

TEST_P(TarFormats, GnuTarArchivesReadBackExactly) {
  graft::testing::TempDir dir("tar");
  const auto expected = sample_tree(dir.path() / "tree");
  const fs::path archive = dir.path() / "tree.tar";
  const std::string command = "tar --format=" + GetParam() + " -C " + (dir.path() / "tree").string() + " -cf " +
                              archive.string() + " . 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const std::string bytes = file_bytes(archive);
  std::map<std::string, std::string> got;
  for (const auto& f : read_tar(bytes)) got[f.path] = std::string(f.bytes);
  EXPECT_EQ(got, expected);

  const auto extracted = graft::scene::extract_tar(bytes, dir.path() / "out");
  EXPECT_EQ(extracted.size(), expected.size());
  for (const auto& [path, content] : expected) EXPECT_EQ(file_bytes(dir.path() / "out" / path), content) << path;
}

INSTANTIATE_TEST_SUITE_P(AllFormats, TarFormats, ::testing::Values("ustar", "pax", "gnu"));

// One header block with a correct checksum, then the content padded to 512.
std::string entry(const std::string& name, char type, const std::string& content, const std::string& prefix = "") {
  std::string header(512, '\0');
  name.copy(header.data(), std::min<size_t>(name.size(), 100));
  std::snprintf(header.data() + 100, 8, "%07o", 0644);
  std::snprintf(header.data() + 124, 12, "%011lo", static_cast<unsigned long>(content.size()));
  header[156] = type;
  std::string("ustar").copy(header.data() + 257, 6);
  header[263] = '0';
  header[264] = '0';
  prefix.copy(header.data() + 345, std::min<size_t>(prefix.size(), 155));
  std::string("        ").copy(header.data() + 148, 8);
  unsigned sum = 0;
  for (unsigned char c : header) sum += c;
  std::snprintf(header.data() + 148, 8, "%06o", sum);
  std::string padded = content;
  padded.resize((content.size() + 511) / 512 * 512, '\0');
  return header + padded;
}
const std::string kEnd(1024, '\0');

std::string refusal(const std::string& archive, const TarLimits& limits = {}) {
  try {
    read_tar(archive, limits);
  } catch (const graft::Error& e) {
    EXPECT_EQ(e.kind(), graft::ErrorKind::BadArgument);
    return e.what();
  }
  return "(accepted)";
}

TEST(TarArchive, HandMadeHeadersReadAsTarWritesThem) {
  const auto files = read_tar(entry("./a.json", '0', "{}") + entry("dir/", '5', "") +
                              entry("b.png", '0', "PNG", "dir/sub") + kEnd);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].path, "a.json");
  EXPECT_EQ(files[1].path, "dir/sub/b.png") << "the ustar prefix joins the name";
  EXPECT_EQ(files[1].bytes, "PNG");
  const auto gnu_long = read_tar(entry("././@LongLink", 'L', std::string(150, 'x') + "/f.txt") +
                                 entry("truncated", '0', "long") + kEnd);
  ASSERT_EQ(gnu_long.size(), 1u);
  EXPECT_EQ(gnu_long[0].path, std::string(150, 'x') + "/f.txt");
  const auto pax = read_tar(entry("PaxHeader", 'x', "20 path=p/q/long.js\n") + entry("short", '0', "x") + kEnd);
  EXPECT_EQ(pax.at(0).path, "p/q/long.js");
  EXPECT_EQ(read_tar(entry("a", '0', "1")).size(), 1u) << "no end blocks: accepted, as tar does";
}

TEST(TarArchive, WhatEachBadArchiveGets) {
  EXPECT_NE(refusal("").find("empty archive"), std::string::npos);
  EXPECT_NE(refusal(std::string(300, 'x')).find("ends inside a header"), std::string::npos);
  std::string damaged = entry("a", '0', "1") + kEnd;
  damaged[0] = 'b';  // the checksum no longer matches
  EXPECT_NE(refusal(damaged).find("checksum"), std::string::npos);
  EXPECT_NE(refusal(entry("link", '2', "") + kEnd).find("symbolic link"), std::string::npos);
  EXPECT_NE(refusal(entry("hard", '1', "") + kEnd).find("hard link"), std::string::npos);
  EXPECT_NE(refusal(entry("dev", '3', "") + kEnd).find("not a plain file"), std::string::npos);
  EXPECT_NE(refusal(entry("/etc/passwd", '0', "x") + kEnd).find("absolute path"), std::string::npos);
  EXPECT_NE(refusal(entry("a/../../x", '0', "x") + kEnd).find("'..'"), std::string::npos);
  EXPECT_NE(refusal(entry("a\\b", '0', "x") + kEnd).find("backslash"), std::string::npos);
  EXPECT_NE(refusal(entry("a", '0', "1") + entry("./a", '0', "2") + kEnd).find("appears twice"), std::string::npos);
  std::string overlong = entry("big", '0', std::string(600, 'x'));
  overlong.resize(512 + 512);  // header says 600 bytes: content runs past the end
  EXPECT_NE(refusal(overlong).find("runs past"), std::string::npos);
  EXPECT_NE(refusal(entry("x", 'L', "name")).find("no entry after it"), std::string::npos);
  EXPECT_NE(refusal(entry("PaxHeader", 'x', "bogus") + entry("a", '0', "") + kEnd).find("pax"), std::string::npos);

  TarLimits small;
  small.max_entries = 2;
  small.max_file_bytes = 10;
  small.max_total_bytes = 15;
  EXPECT_NE(refusal(entry("a", '0', "1") + entry("b", '0', "2") + entry("c", '0', "3") + kEnd, small).find("entries"),
            std::string::npos);
  EXPECT_NE(refusal(entry("a", '0', std::string(11, 'x')) + kEnd, small).find("over the limit"), std::string::npos);
  EXPECT_NE(refusal(entry("a", '0', std::string(8, 'x')) + entry("b", '0', std::string(8, 'y')) + kEnd, small)
                .find("more than 15 bytes"),
            std::string::npos);
}

TEST(TarArchive, ExtractRefusesAFileThatIsAlsoAFolderAndAnExistingTarget) {
  graft::testing::TempDir dir("tar");
  EXPECT_THROW(graft::scene::extract_tar(entry("a", '0', "1") + entry("a/b", '0', "2") + kEnd, dir.path() / "x"),
               graft::Error);
  EXPECT_THROW(graft::scene::extract_tar(entry("a", '0', "1") + kEnd, dir.path()), graft::Error)
      << "the target folder must be new";
}

}  // namespace
