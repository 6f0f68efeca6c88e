// bundled_data_dir(): DEXHAND_DATA_DIR wins (and a wrong one is named, not skipped);
// without it the test binary (build/tests/cpp/, inside the source tree) finds urdf/ above
// it at run time, with no source path compiled in.
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "dexhand/model/data_dir.hpp"
#include "dexhand/model/hand_model.hpp"
#include "dexhand/model/object_model.hpp"

namespace dexhand {
namespace {

namespace fs = std::filesystem;

TEST(DataDir, FoundAtRunTimeAndOverriddenByTheEnvironment) {
  unsetenv("DEXHAND_DATA_DIR");
  const fs::path found = bundled_data_dir();
  EXPECT_TRUE(fs::is_regular_file(found / "utah_mit_hand.urdf"));
  EXPECT_TRUE(fs::is_regular_file(found / "objects" / "block.urdf"));
  // The tests run from the repository root: it is this tree's urdf/.
  EXPECT_TRUE(fs::equivalent(found, fs::current_path() / "urdf"));

  // A copy elsewhere, named by the environment variable, is used instead.
  const fs::path tmp = fs::temp_directory_path() / ("dexhand_data_" + std::to_string(getpid()));
  fs::create_directories(tmp / "objects");
  fs::copy_file(found / "utah_mit_hand.urdf", tmp / "utah_mit_hand.urdf", fs::copy_options::overwrite_existing);
  fs::copy_file(found / "utah_mit_hand.tendons.yaml", tmp / "utah_mit_hand.tendons.yaml",
                fs::copy_options::overwrite_existing);
  fs::copy_file(found / "objects" / "block.urdf", tmp / "objects" / "block.urdf",
                fs::copy_options::overwrite_existing);
  setenv("DEXHAND_DATA_DIR", tmp.c_str(), 1);
  EXPECT_EQ(fs::path(bundled_data_dir()), tmp);
  EXPECT_EQ(fs::path(HandModel::default_urdf_path()), tmp / "utah_mit_hand.urdf");
  EXPECT_EQ(ObjectModel::bundled("block").name, ObjectModel::from_urdf((found / "objects" / "block.urdf").string()).name);
  fs::remove(tmp / "objects" / "block.urdf");
  EXPECT_THROW(ObjectModel::bundled("block"), std::runtime_error);  // not the source tree's

  setenv("DEXHAND_DATA_DIR", "/no/such/dir", 1);
  try {
    bundled_data_dir();
    ADD_FAILURE() << "a wrong DEXHAND_DATA_DIR was skipped";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/dir"), std::string::npos);
  }
  unsetenv("DEXHAND_DATA_DIR");
  fs::remove_all(tmp);
}

}  // namespace
}  // namespace dexhand
