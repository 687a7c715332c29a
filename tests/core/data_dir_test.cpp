// Where the libraries look for models/ and scenes/ (core/data_dir.h): SEMSAFE_DATA_DIR wins as
// given; without it a build-tree program reads the source tree. (The rule for a program installed
// in PREFIX/bin is tested on a real install by tests/package/.)
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include "core/data_dir.h"

namespace semsafe::core {
namespace {

// Sets (or, with nullopt, unsets) SEMSAFE_DATA_DIR for the test's lifetime.
class DataDirEnv {
 public:
  explicit DataDirEnv(const std::optional<std::string>& value) {
    if (const char* old = std::getenv("SEMSAFE_DATA_DIR")) old_ = old;
    if (value) setenv("SEMSAFE_DATA_DIR", value->c_str(), 1);
    else unsetenv("SEMSAFE_DATA_DIR");
  }
  ~DataDirEnv() {
    if (old_) setenv("SEMSAFE_DATA_DIR", old_->c_str(), 1);
    else unsetenv("SEMSAFE_DATA_DIR");
  }

 private:
  std::optional<std::string> old_;
};

TEST(DataDir, TheEnvironmentVariableWinsAsGivenEvenWhenItDoesNotExist) {
  DataDirEnv env(std::string("/nonexistent/semsafe-data"));
  const DataDir d = locate_data_dir();
  EXPECT_EQ(d.path, "/nonexistent/semsafe-data");
  EXPECT_STREQ(d.origin, "SEMSAFE_DATA_DIR");
  EXPECT_EQ(data_dir(), d.path);
}

TEST(DataDir, WithoutItABuildTreeProgramReadsTheSourceTree) {
  DataDirEnv env(std::nullopt);
  const DataDir d = locate_data_dir();
  EXPECT_STREQ(d.origin, "source tree");
  EXPECT_TRUE(std::filesystem::exists(d.path + "/scenes/laptop_books.json")) << d.path;
  EXPECT_TRUE(std::filesystem::exists(d.path + "/models/fr3.xml")) << d.path;
}

TEST(DataDir, AnEmptyVariableCountsAsUnset) {
  DataDirEnv env(std::string(""));
  EXPECT_STREQ(locate_data_dir().origin, "source tree");
}

}  // namespace
}  // namespace semsafe::core
