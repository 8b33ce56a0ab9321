// The one JSON reader (common/json_document.hpp, issue 14): depth, duplicate keys, size and file
// type are refused with a ConfigError, never a crash or a hang; files named relative to the configs
// folder stay inside it after links (common/data_dirs.hpp, config_file).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include <fcntl.h>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <string>

#include "cli_support.hpp"
#include "config_error.hpp"
#include "data_dirs.hpp"
#include "json_document.hpp"
#include "scene_io.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {

using hvi::test::TempDir;

std::string nested_arrays(int depth) { return std::string(depth, '[') + std::string(depth, ']'); }

// The ConfigError `action` throws (a failure when it throws none).
hvi::ConfigError refusal(const std::function<void()>& action) {
  try {
    action();
  } catch (const hvi::ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted";
  return hvi::ConfigError("", "");
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(JsonDocument, NestingUpToTheLimitIsReadAndDeeperIsRefusedAtOnce) {
  EXPECT_EQ(hvi::parse_json_document(nested_arrays(hvi::max_json_nesting)).size(), 1u);
  EXPECT_TRUE(contains(refusal([] { hvi::parse_json_document(nested_arrays(hvi::max_json_nesting + 1)); }).what(),
                       "nested deeper than 64 levels"));
  // 100k levels, and a document that only opens them: refused as the parser reaches level 65.
  const auto start = std::chrono::steady_clock::now();
  EXPECT_TRUE(contains(refusal([] { hvi::parse_json_document(nested_arrays(100000)); }).what(), "nested deeper"));
  EXPECT_TRUE(contains(refusal([] { hvi::parse_json_document(std::string(10'000'000, '[')); }).what(), "nested"));
  const std::string objects = [] {
    std::string text;
    for (int i = 0; i < 100000; ++i) text += "{\"a\":";
    return text + "1" + std::string(100000, '}');
  }();
  EXPECT_TRUE(contains(refusal([&] { hvi::parse_json_document(objects); }).what(), "nested deeper"));
  EXPECT_LT(std::chrono::steady_clock::now() - start, 2s);
}

TEST(JsonDocument, DuplicateKeyIsRefusedNamingItsPath) {
  EXPECT_EQ(refusal([] { hvi::parse_json_document(R"({"name": "a", "name": "b"})"); }).field, "name");
  const hvi::ConfigError nested =
      refusal([] { hvi::parse_json_document(R"({"blocks": [{"r_mm": [0, 1]}, {"cells": 1, "cells": 2}]})"); });
  EXPECT_EQ(nested.field, "blocks[1].cells");
  EXPECT_TRUE(contains(nested.reason, "given twice"));
  // The same key in two objects is no duplicate.
  EXPECT_NO_THROW(hvi::parse_json_document(R"({"a": {"x": 1}, "b": {"x": 2}, "c": [{"x": 1}, {"x": 2}]})"));
}

TEST(JsonDocument, MalformedAndOversizedTextIsRefused) {
  EXPECT_TRUE(contains(refusal([] { hvi::parse_json_document("{\"a\": }"); }).what(), "invalid JSON: parse error"));
  EXPECT_TRUE(contains(refusal([] { hvi::parse_json_document("{\"a\": 1e999}"); }).what(), "invalid JSON"));
  const std::string big(hvi::max_json_bytes + 1, ' ');
  EXPECT_TRUE(contains(refusal([&] { hvi::parse_json_document(big); }).what(), "at most 16 MiB"));
}

TEST(JsonDocument, FileRefusalsNameTheFile) {
  TempDir dir;
  const std::string deep = dir.write("deep.json", nested_arrays(100000)).string();
  const hvi::ConfigError e = refusal([&] { hvi::load_json_file(deep); });
  EXPECT_EQ(e.field, deep);
  EXPECT_TRUE(contains(e.reason, "nested deeper"));

  const std::string dup = dir.write("dup.json", R"({"mesh": {"size_mm": 1, "size_mm": 0.001}})").string();
  EXPECT_EQ(refusal([&] { hvi::load_json_file(dup); }).reason.rfind("mesh.size_mm: key given twice", 0), 0u);

  EXPECT_TRUE(contains(refusal([&] { hvi::load_json_file(dir.path.string()); }).reason, "is a directory"));
  EXPECT_TRUE(contains(refusal([] { hvi::load_json_file("/dev/null"); }).reason, "not a regular file"));
  EXPECT_TRUE(
      contains(refusal([&] { hvi::load_json_file((dir.path / "none.json").string()); }).reason, "cannot open file"));
}

TEST(JsonDocument, OversizedFileIsRefusedWithoutReadingIt) {
  TempDir dir;
  const fs::path big = dir.path / "big.json";
  { std::ofstream(big) << "["; }
  fs::resize_file(big, 100'000'000);  // sparse: 100 MB that cost nothing to make
  const auto start = std::chrono::steady_clock::now();
  const hvi::ConfigError e = refusal([&] { hvi::load_json_file(big.string()); });
  EXPECT_TRUE(contains(e.reason, "is 100000000 bytes")) << e.what();
  EXPECT_LT(std::chrono::steady_clock::now() - start, 1s);
}

TEST(JsonDocument, FifoIsRefusedWithoutBlocking) {
  TempDir dir;
  const fs::path fifo = dir.path / "scene.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  auto read = std::async(std::launch::async, [&] {
    try {
      hvi::load_json_file(fifo.string());
    } catch (const hvi::ConfigError& e) {
      return std::string(e.reason);
    }
    return std::string("accepted");
  });
  if (read.wait_for(5s) != std::future_status::ready) {
    ADD_FAILURE() << "reading a FIFO blocked";
    const int writer = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);  // lets the blocked reader go
    if (writer >= 0) ::close(writer);
  }
  EXPECT_TRUE(contains(read.get(), "not a regular file"));
}

TEST(JsonDocument, SetValuesGoThroughTheSameReader) {
  json scene = json::object();
  EXPECT_EQ(refusal([&] { hvi::apply_override(scene, "description=" + nested_arrays(60000)); }).field, "description");
  EXPECT_EQ(refusal([&] { hvi::apply_override(scene, R"(projectile={"a": 1, "a": 2})"); }).field, "projectile.a");
  EXPECT_EQ(refusal([&] { hvi::apply_override(scene, R"(blocks=[{"b": 1, "b": 2}])"); }).field, "blocks[0].b");
  hvi::apply_override(scene, "description=[[[unbalanced");  // not JSON: a string, as before
  EXPECT_EQ(scene["description"], "[[[unbalanced");
}

TEST(ConfigFile, LinksAreFollowedAndMustStayInsideTheConfigsFolder) {
  TempDir dir;
  const fs::path configs = dir.path / "configs";
  dir.write("configs/materials/real.json", "{}");
  dir.write("secret/passwd", "root:x:0:0:SECRET-BYTES");
  fs::create_symlink("real.json", configs / "materials" / "alias.json");  // inside: followed
  fs::create_symlink(dir.path / "secret" / "passwd", configs / "materials" / "passwd.json");
  fs::create_symlink("../../secret/passwd", configs / "materials" / "relative.json");
  ::setenv("HVI_CONFIG_DIR", configs.c_str(), 1);
  EXPECT_EQ(hvi::config_file("materials/alias.json", "material"), fs::canonical(configs / "materials" / "real.json"));
  EXPECT_FALSE(hvi::config_file("materials/none.json", "material").has_value());
  for (const char* escaping : {"materials/passwd.json", "materials/relative.json", "../secret/passwd"}) {
    const hvi::ConfigError e = refusal([&] { hvi::config_file(escaping, "target.material"); });
    EXPECT_EQ(e.field, "target.material");
    EXPECT_TRUE(contains(e.reason, "leads outside the configs folder")) << e.what();
    EXPECT_FALSE(contains(e.what(), "SECRET")) << e.what();
    EXPECT_FALSE(contains(e.what(), dir.path.string())) << e.what();  // no absolute path
  }
  EXPECT_TRUE(contains(refusal([] { hvi::config_file("/etc/passwd", "shield"); }).reason, "relative"));
  ::unsetenv("HVI_CONFIG_DIR");
}
