#include "io/dds/error.h"

namespace trellis::dds {

namespace {
std::string compose(std::string_view context, dds_return_t code) {
  std::string s(context);
  s += ": ";
  s += retcode_text(code);
  s += " (";
  s += std::to_string(code);
  s += ")";
  return s;
}
}  // namespace

Error::Error(std::string_view context, dds_return_t code)
    : std::runtime_error(compose(context, code)), code_(code) {}

std::string retcode_text(dds_return_t code) {
  const char* text = dds_strretcode(code);
  return text ? std::string(text) : std::string("unknown DDS return code");
}

dds_return_t check(dds_return_t rc, std::string_view context) {
  if (rc < 0) throw Error(context, rc);
  return rc;
}

}  // namespace trellis::dds
