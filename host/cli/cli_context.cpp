#include "host/cli/cli.hpp"

namespace triview {

ClContext& CliContext::cl() {
  if (!cl_) cl_ = std::make_unique<ClContext>(device_spec);
  return *cl_;
}

}  // namespace triview
