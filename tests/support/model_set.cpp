#include <algorithm>

#include "test_support.h"

namespace mhx::test {

std::vector<std::string> models() {
#if defined(MEDIALHEX_HEXME_SET)
  return hexme_generic();
#else
  return builtin_specs();
#endif
}

std::vector<std::string> models_except(std::initializer_list<const char*> left_out) {
  std::vector<std::string> out;
  for (const auto& m : models())
    if (std::none_of(left_out.begin(), left_out.end(), [&](const char* x) { return m.find(x) != std::string::npos; }))
      out.push_back(m);
  return out;
}

}  // namespace mhx::test
