// libFuzzer target: the TOML configuration reader of `tunebench simulate --config`
// (problems/servo/servo_config read_toml_settings and apply_toml) on the binder simulate uses.
// Only tb::InputError may escape. The reader takes a path, so each input goes through an in-memory file.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "core/options.hpp"
#include "problems/servo/servo_config.hpp"
#include "problems/servo/simulate.hpp"

namespace {

// An in-memory file (memfd), read through its /proc/self/fd path: no disk I/O per input.
int scratch_fd() {
  static const int fd = ::memfd_create("tunebench_fuzz_toml", 0);
  return fd;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const int fd = scratch_fd();
  if (fd < 0 || ::ftruncate(fd, 0) != 0 || ::pwrite(fd, data, size, 0) != static_cast<ssize_t>(size)) __builtin_trap();
  const std::filesystem::path file = "/proc/self/fd/" + std::to_string(fd);
  tb::servo::ServoConfig cfg;
  tb::servo::SimOptions sim;
  tb::OptionBinder binder("simulate");
  cfg.bind(binder);
  sim.bind(binder, "sim.");
  try {
    (void)tb::servo::read_toml_settings(file);
    tb::servo::apply_toml(file, binder);
    (void)cfg.validate();
  } catch (const tb::InputError&) {
  }
  return 0;
}
