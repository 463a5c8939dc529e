// The main() of every test binary. CTest runs two test processes at once, so each process works
// in a folder of its own, <build>/test_work/<binary>.<pid>, and no two ever share a file they
// write, whatever names their tests use. The folder is removed when every test passed and kept
// for a look when one failed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  namespace fs = std::filesystem;
  const fs::path home = fs::current_path();
  const fs::path dir = home / "test_work" /
                       (fs::path(argv[0]).filename().string() + "." + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::current_path(dir);
  const int failed = RUN_ALL_TESTS();
  fs::current_path(home);
  std::error_code ec;
  if (failed == 0) fs::remove_all(dir, ec);
  return failed;
}
