#include <dlfcn.h>

#include <stdexcept>

#include "wbc/sim/sim_backend.hpp"

namespace wbc {

std::unique_ptr<SimBackend> open_sim_backend(const std::string& dir, const std::string& name) {
  const std::string lib = dir + "/wbc_simbackend_" + name + ".so";
  // Never unloaded: the backend's code must outlive every object it created.
  void* h = dlopen(lib.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  if (!h) throw std::runtime_error("backend '" + name + "' is not available: " + dlerror());
  auto abi = reinterpret_cast<const char* (*)()>(dlsym(h, "wbc_sim_backend_abi"));
  auto create = reinterpret_cast<SimBackend* (*)()>(dlsym(h, "wbc_sim_backend_create"));
  const std::string expected = name + " " WBC_STR(WBC_ABI_VERSION_NUMBER) " " WBC_COMPILER_ID;
  if (!abi || !create || expected != abi())
    throw std::runtime_error(lib + " is not a compatible backend (expected '" + expected + "')");
  return std::unique_ptr<SimBackend>(create());
}

}  // namespace wbc
