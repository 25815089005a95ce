#pragma once
// What the pipeline verification tests share: a scratch directory per test, and `vibrobed run`
// of a pipeline through the real binary with its probes read back (the same path as a user's run).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "framework/io/h5.hpp"

namespace vb::testing {

namespace fs = std::filesystem;

// A scratch directory per test, removed afterwards.
struct Scratch {
  fs::path dir;
  explicit Scratch(const std::string& name)
      : dir(fs::temp_directory_path() / ("vibrobed_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

inline std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// `vibrobed run PIPELINE -o OUT --overwrite --set ...` on one thread, or with an empty pipeline
// `vibrobed run --resume OUT --set ...` (continuing OUT from its last checkpoint); the output is
// appended to OUT.log. Returns the exit code.
inline int vibrobed_run(const std::string& pipeline, const fs::path& out, const std::vector<std::string>& sets) {
  std::string cmd = "OMP_NUM_THREADS=1 " + quoted(VIBROBED_BINARY) + " run " +
                    (pipeline.empty() ? "--resume " + quoted(out.string())
                                      : quoted(pipeline) + " -o " + quoted(out.string()) + " --overwrite");
  for (const auto& s : sets) cmd += " --set " + quoted(s);
  cmd += " >> " + quoted(out.string() + ".log") + " 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

inline std::string log_of(const fs::path& out) {
  std::ifstream f(out.string() + ".log");
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

inline std::vector<double> series(const fs::path& out, const std::string& dataset) {
  auto f = io::H5File::open_read((out / "probes.h5").string());
  return io::read_double_dataset(f.id(), dataset);
}

}  // namespace vb::testing
