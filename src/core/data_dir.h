// Where semsafe's data (models/, scenes/, llm/data/, bench/configs/, bench/plots/) is found at run
// time, decided in one place for every library and program: a program in the build tree reads the
// source tree, an installed one (cmake --install, any --prefix) the data installed beside it.
#pragma once

#include <string>

namespace semsafe::core {

struct DataDir {
  std::string path;
  const char* origin = "";   // which rule chose it, for messages: "SEMSAFE_DATA_DIR", ...
};

// The first of:
//   1. $SEMSAFE_DATA_DIR when set and not empty, as given (a wrong one shows in the file errors);
//   2. <folder of the running program>/../share/semsafe when it holds scenes/ (a program installed
//      in PREFIX/bin: the relocatable default of an install);
//   3. the source tree these libraries were built from, when it holds scenes/;
//   4. the configured install prefix's share/semsafe (CMAKE_INSTALL_PREFIX when configured), when
//      it holds scenes/ (a program elsewhere linking an install whose source tree is gone).
// When none holds scenes/, the source tree, so that the errors that follow name a path.
// Read anew at each call: the environment may change (tests set SEMSAFE_DATA_DIR per case).
DataDir locate_data_dir();
std::string data_dir();   // locate_data_dir().path

}  // namespace semsafe::core
