// Errors of the DDS transport: one exception type that carries the DDS return code and its text.
#pragma once

#include <dds/dds.h>

#include <stdexcept>
#include <string>
#include <string_view>

namespace trellis::dds {

// Thrown when creating or configuring a DDS entity fails. what() reads
// "<context>: <dds_strretcode(code)> (<code>)", e.g.
// "create participant on domain 300: Bad Parameter (-3)".
class Error : public std::runtime_error {
 public:
  Error(std::string_view context, dds_return_t code);
  dds_return_t code() const noexcept { return code_; }

 private:
  dds_return_t code_;
};

// The text of a DDS return code ("Timeout", "Precondition Not Met", ...), from dds_strretcode.
std::string retcode_text(dds_return_t code);

// Throws Error(context, rc) when rc < 0; returns rc otherwise. Entity handles (> 0) pass through.
dds_return_t check(dds_return_t rc, std::string_view context);

}  // namespace trellis::dds
